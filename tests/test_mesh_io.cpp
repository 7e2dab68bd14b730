// Round trips and format features of mesh I/O.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/synth.h>

#include "test_support.h"

namespace cranio::test {
namespace {

Mesh sample_mesh() {
  // Coordinates exactly representable in float32, so that binary STL can
  // round-trip them exactly too.
  Mesh m = icosphere(50.0, 4).mesh;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    for (int c = 0; c < 3; ++c) m.V(i, c) = static_cast<double>(static_cast<float>(m.V(i, c)));
  return m;
}

Mesh with_attributes(Mesh m) {
  m.colors.resize(m.V.rows(), 3);
  Eigen::VectorXd H(m.V.rows());
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    m.colors.row(i) << static_cast<std::uint8_t>(i % 256), static_cast<std::uint8_t>((3 * i) % 256),
        static_cast<std::uint8_t>((7 * i) % 256);
    H(i) = 0.02 + 1e-5 * static_cast<double>(i);
  }
  m.arrays["H"] = H;
  return m;
}

double max_relative_error(const MatrixX3d& a, const MatrixX3d& b) {
  return ((a - b).cwiseAbs().array() / (a.cwiseAbs().array() + 1e-30)).maxCoeff();
}

TEST(MeshIo, BinaryPlyRoundTripIsExact) {
  ScratchDir dir;
  const Mesh m = with_attributes(sample_mesh());
  write_mesh(m, dir / "a.ply");
  const Mesh r = read_mesh(dir / "a.ply");
  EXPECT_EQ(r.V, m.V);
  EXPECT_EQ(r.F, m.F);
  EXPECT_EQ(r.colors, m.colors);
  ASSERT_TRUE(r.arrays.count("H"));
  EXPECT_EQ(r.arrays.at("H"), m.arrays.at("H"));
}

TEST(MeshIo, AsciiPlyRoundTripWithinTolerance) {
  ScratchDir dir;
  const Mesh m = with_attributes(icosphere(73.3, 5).mesh);
  write_mesh(m, dir / "a.ply", {.ascii = true});
  EXPECT_NE(read_file(dir / "a.ply").find("format ascii"), std::string::npos);
  const Mesh r = read_mesh(dir / "a.ply");
  EXPECT_LE(max_relative_error(r.V, m.V), 1e-6);
  EXPECT_EQ(r.F, m.F);
  EXPECT_EQ(r.colors, m.colors);
  EXPECT_LE((r.arrays.at("H") - m.arrays.at("H")).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(MeshIo, ObjRoundTrip) {
  ScratchDir dir;
  const Mesh m = icosphere(61.7, 5).mesh;
  write_mesh(m, dir / "a.obj");
  const Mesh r = read_mesh(dir / "a.obj");
  EXPECT_LE(max_relative_error(r.V, m.V), 1e-6);
  EXPECT_EQ(r.F, m.F);
}

TEST(MeshIo, BinaryStlRoundTripIsExactAfterCornerMerge) {
  ScratchDir dir;
  const Mesh m = sample_mesh();
  write_mesh(m, dir / "a.stl");
  const Mesh r = read_mesh(dir / "a.stl");
  // Corners are merged back: the same vertex count, and each face's corners
  // are the same points in the same order.
  ASSERT_EQ(r.V.rows(), m.V.rows());
  ASSERT_EQ(r.F.rows(), m.F.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(r.V.row(r.F(f, k)), m.V.row(m.F(f, k)));
}

TEST(MeshIo, AsciiStlRoundTrip) {
  ScratchDir dir;
  const Mesh m = icosphere(20.0, 3).mesh;
  write_mesh(m, dir / "a.stl", {.ascii = true});
  EXPECT_EQ(read_file(dir / "a.stl").rfind("solid", 0), 0u);
  const Mesh r = read_mesh(dir / "a.stl");
  ASSERT_EQ(r.V.rows(), m.V.rows());
  ASSERT_EQ(r.F.rows(), m.F.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ASSERT_LE((r.V.row(r.F(f, k)) - m.V.row(m.F(f, k))).norm(), 1e-9);
}

TEST(MeshIo, VtpRoundTripKeepsArraysAndColors) {
  ScratchDir dir;
  Mesh m = with_attributes(icosphere(33.0, 6).mesh);
  m.arrays["Normals"] = m.V.rowwise().normalized();
  m.frame = Frame::Lps;
  write_mesh(m, dir / "a.vtp");
  const Mesh r = read_mesh(dir / "a.vtp");
  EXPECT_EQ(r.V, m.V);
  EXPECT_EQ(r.F, m.F);
  EXPECT_EQ(r.colors, m.colors);
  EXPECT_EQ(r.arrays.at("H"), m.arrays.at("H"));
  EXPECT_EQ(r.arrays.at("Normals"), m.arrays.at("Normals"));
  EXPECT_EQ(r.frame, Frame::Lps);
}

TEST(MeshIo, LegacyVtkRoundTripKeepsArrays) {
  ScratchDir dir;
  const Mesh m = with_attributes(icosphere(12.5, 4).mesh);
  write_mesh(m, dir / "a.vtk");
  const Mesh r = read_mesh(dir / "a.vtk");
  EXPECT_EQ(r.V, m.V);
  EXPECT_EQ(r.F, m.F);
  EXPECT_EQ(r.colors, m.colors);
  EXPECT_EQ(r.arrays.at("H"), m.arrays.at("H"));
}

TEST(MeshIo, TexturedObjKeepsOneVertexPerVLine) {
  // A 3dMD-style textured quad strip: uv indices differ from vertex indices
  // (each corner has its own uv), normals are indexed too.
  ScratchDir dir;
  write_file(dir / "t.obj",
             "mtllib t.mtl\n"
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0\nvt 0.5 1\nvt 0.9 0.1\nvt 0.1 0.9\n"
             "vn 0 0 1\n"
             "usemtl skin\n"
             "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
             "f 2/5/1 5/7/1 6/8/1 3/6/1\n");
  const Mesh m = read_mesh(dir / "t.obj");
  EXPECT_EQ(m.V.rows(), 6);
  EXPECT_EQ(m.F.rows(), 4);  // two quads, fan-triangulated
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(m.F.row(2), Eigen::RowVector3i(1, 4, 5));
}

TEST(MeshIo, ObjNegativeIndicesAndVertexNormalOnlyFaces) {
  ScratchDir dir;
  write_file(dir / "n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf -3//1 -2//1 -1//1\n");
  const Mesh m = read_mesh(dir / "n.obj");
  ASSERT_EQ(m.F.rows(), 1);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(MeshIo, PlyPolygonsAreTriangulatedAndExtraPropertiesKept) {
  ScratchDir dir;
  write_file(dir / "q.ply",
             "ply\nformat ascii 1.0\ncomment quad with quality\n"
             "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float quality\n"
             "element face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
             "end_header\n0 0 0 0.5\n1 0 0 1.5\n1 1 0 2.5\n0 1 0 3.5\n4 0 1 2 3 7\n");
  const Mesh m = read_mesh(dir / "q.ply");
  EXPECT_EQ(m.F.rows(), 2);
  ASSERT_TRUE(m.arrays.count("quality"));
  EXPECT_DOUBLE_EQ(m.arrays.at("quality")(3, 0), 3.5);
}

TEST(MeshIo, BigEndianPlyIsRead) {
  ScratchDir dir;
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put_be = [&](auto v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    for (int i = static_cast<int>(sizeof v) - 1; i >= 0; --i) bytes += b[i];
  };
  const float xyz[9] = {0, 0, 0, 2.5f, 0, 0, 0, 4.25f, 0};
  for (float f : xyz) put_be(f);
  bytes += static_cast<char>(3);
  for (int i : {0, 1, 2}) put_be(static_cast<std::int32_t>(i));
  write_file(dir / "be.ply", bytes);
  const Mesh m = read_mesh(dir / "be.ply");
  EXPECT_DOUBLE_EQ(m.V(1, 0), 2.5);
  EXPECT_DOUBLE_EQ(m.V(2, 1), 4.25);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 1, 2));
}

TEST(MeshIo, OffIsReadWithFaceColours) {
  ScratchDir dir;
  write_file(dir / "t.off",
             "OFF\n# tetrahedron\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
             "3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const Mesh m = read_mesh(dir / "t.off");
  EXPECT_EQ(m.V.rows(), 4);
  EXPECT_EQ(m.F.rows(), 4);
  EXPECT_EQ(m.F.row(0), Eigen::RowVector3i(0, 2, 1));
  EXPECT_NEAR(mesh_info(m).volume_mm3.value(), 1.0 / 6.0, 1e-12);
}

TEST(MeshIo, StlCornersAreMerged) {
  ScratchDir dir;
  const Mesh cube = unit_cube();
  write_mesh(cube, dir / "c.stl");
  const Mesh r = read_mesh(dir / "c.stl");
  EXPECT_EQ(r.V.rows(), 8);  // not 36 corners
  const MeshInfo info = mesh_info(r);
  EXPECT_TRUE(info.closed());
  EXPECT_NEAR(info.volume_mm3.value(), 1.0, 1e-12);
}

TEST(MeshIo, ConvertChainPreservesGeometry) {
  ScratchDir dir;
  const Mesh m = icosphere(40.0, 8).mesh;
  write_mesh(m, dir / "a.vtp");
  write_mesh(read_mesh(dir / "a.vtp"), dir / "b.ply");
  write_mesh(read_mesh(dir / "b.ply"), dir / "c.obj");
  const Mesh r = read_mesh(dir / "c.obj");
  EXPECT_EQ(r.F, m.F);
  EXPECT_LE(max_relative_error(r.V, m.V), 1e-12);
}

TEST(MeshIo, RealInfantTemplateReads) {
  if (!has_shared_data()) GTEST_SKIP() << "shared data not present";
  const Mesh m = read_mesh(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp");
  EXPECT_EQ(m.V.rows(), 14969);
  EXPECT_EQ(m.F.rows(), 29550);
  EXPECT_TRUE(m.arrays.count("BoneLabels"));
  EXPECT_TRUE(m.arrays.count("Normals"));
  EXPECT_EQ(m.arrays.at("Normals").cols(), 3);
}

TEST(MeshIo, WriteIsAtomicAndLeavesNoTemporaries) {
  ScratchDir dir;
  write_mesh(icosphere(10, 3).mesh, dir / "a.ply");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
  // A failed write (unknown extension) leaves nothing behind.
  EXPECT_THROW(write_mesh(icosphere(10, 3).mesh, dir / "a.xyz"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.xyz"));
}

}  // namespace
}  // namespace cranio::test
