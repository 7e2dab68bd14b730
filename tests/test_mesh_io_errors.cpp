// Every malformed input gives an InputError that names the file and the
// offending element, and nothing crashes.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/synth.h>

#include "test_support.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

// Reads `path`, expects InputError, returns its message.
std::string read_error(const fs::path& path) {
  try {
    read_mesh(path);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "message must be one line";
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return {};
}

TEST(MeshIoErrors, TruncatedBinaryPly) {
  ScratchDir dir;
  write_mesh(icosphere(10, 6).mesh, dir / "full.ply");
  const std::string bytes = read_file(dir / "full.ply");
  write_file(dir / "cut.ply", bytes.substr(0, bytes.size() * 2 / 3));
  EXPECT_NE(read_error(dir / "cut.ply").find("truncated"), std::string::npos);
  // Cut inside the vertex block: the message names the vertex element.
  write_file(dir / "cut2.ply", bytes.substr(0, bytes.find("end_header") + 200));
  EXPECT_NE(read_error(dir / "cut2.ply").find("truncated"), std::string::npos);
}

TEST(MeshIoErrors, PlyWithTwoVertexElementsIsRefused) {
  // Used to abort in CRANIO_ASSERT, or to read and then abort on writing.
  ScratchDir dir;
  const std::string vertices = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  write_file(dir / "two.ply", "ply\nformat ascii 1.0\n" + vertices + vertices +
                                  "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                  "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 1\n0 1 1\n3 0 1 2\n");
  EXPECT_NE(read_error(dir / "two.ply").find("more than one vertex element"), std::string::npos);
}

TEST(MeshIoErrors, LegacyVtkCellsAreCheckedBeforeVtkReadsThem) {
  // "POLYGONS 1 4" then "100000 0 1 2" crashed VTK's reader (exit 139).
  ScratchDir dir;
  const std::string head =
      "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n";
  write_file(dir / "count.vtk", head + "POLYGONS 1 4\n100000 0 1 2\n");
  EXPECT_NE(read_error(dir / "count.vtk").find("announces 100000 points"), std::string::npos);
  write_file(dir / "index.vtk", head + "POLYGONS 1 4\n3 0 1 7\n");
  EXPECT_NE(read_error(dir / "index.vtk").find("vertex index 7 outside the 3 points"), std::string::npos);
  write_file(dir / "size.vtk", head + "POLYGONS 1 5\n3 0 1 2\n");
  EXPECT_NE(read_error(dir / "size.vtk").find("POLYGONS"), std::string::npos);
  write_file(dir / "points.vtk", "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET POLYDATA\nPOINTS 300 float\n0 0 0\n");
  EXPECT_NE(read_error(dir / "points.vtk").find("truncated"), std::string::npos);
  // A well-formed file still reads (format 3 here; cranio writes format 5.1).
  write_file(dir / "ok.vtk", head + "POLYGONS 1 4\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(dir / "ok.vtk").F.rows(), 1);
}

TEST(MeshIoErrors, PlyFaceIndexOutOfRange) {
  ScratchDir dir;
  write_file(dir / "bad.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n");
  const std::string msg = read_error(dir / "bad.ply");
  EXPECT_NE(msg.find("face 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
}

TEST(MeshIoErrors, ObjFaceIndexOutOfRange) {
  ScratchDir dir;
  write_file(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_NE(read_error(dir / "bad.obj").find("out of range"), std::string::npos);
}

TEST(MeshIoErrors, NanCoordinate) {
  ScratchDir dir;
  write_file(dir / "nan.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  const std::string msg = read_error(dir / "nan.ply");
  EXPECT_NE(msg.find("vertex 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
  write_file(dir / "nan.obj", "v 0 0 0\nv 1 0 inf\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(read_error(dir / "nan.obj").find("vertex 1"), std::string::npos);
  // Binary: a NaN written in a real binary PLY.
  Mesh m = icosphere(10, 2).mesh;
  m.V(5, 2) = std::numeric_limits<double>::quiet_NaN();
  write_mesh(m, dir / "nanbin.ply");
  EXPECT_NE(read_error(dir / "nanbin.ply").find("vertex 5"), std::string::npos);
}

TEST(MeshIoErrors, EmptyFile) {
  ScratchDir dir;
  for (const char* name : {"e.ply", "e.obj", "e.stl", "e.off", "e.vtp", "e.vtk"}) {
    write_file(dir / name, "");
    EXPECT_NE(read_error(dir / name).find("empty"), std::string::npos) << name;
  }
}

TEST(MeshIoErrors, MeshWithoutVerticesOrFaces) {
  ScratchDir dir;
  write_file(dir / "none.obj", "# nothing here\n");
  EXPECT_NE(read_error(dir / "none.obj").find("no vertices"), std::string::npos);
  write_file(dir / "cloud.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_NE(read_error(dir / "cloud.obj").find("no faces"), std::string::npos);
  EXPECT_NO_THROW(read_mesh(dir / "cloud.obj", {.allow_point_cloud = true}));
}

TEST(MeshIoErrors, UnknownExtension) {
  ScratchDir dir;
  write_file(dir / "head.xyz", "1 2 3\n");
  EXPECT_NE(read_error(dir / "head.xyz").find("unknown mesh extension"), std::string::npos);
}

TEST(MeshIoErrors, DirectoryGivenAsMesh) {
  ScratchDir dir;
  fs::create_directories(dir / "scan.ply");
  EXPECT_NE(read_error(dir / "scan.ply").find("folder"), std::string::npos);
}

TEST(MeshIoErrors, MissingFile) {
  ScratchDir dir;
  EXPECT_NE(read_error(dir / "missing.ply").find("not found"), std::string::npos);
}

TEST(MeshIoErrors, BadPlyHeader) {
  ScratchDir dir;
  write_file(dir / "h.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty quaternion x\nend_header\n");
  EXPECT_NE(read_error(dir / "h.ply").find("header line 4"), std::string::npos);
  write_file(dir / "noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  EXPECT_NE(read_error(dir / "noend.ply").find("end_header"), std::string::npos);
  write_file(dir / "notply.ply", "solid x\n");
  EXPECT_NE(read_error(dir / "notply.ply").find("not a PLY"), std::string::npos);
}

TEST(MeshIoErrors, HugeElementCountIsTruncationNotAllocation) {
  ScratchDir dir;
  write_file(dir / "huge.ply",
             "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\nproperty float x\n"
             "property float y\nproperty float z\nend_header\n\x01\x02");
  EXPECT_NE(read_error(dir / "huge.ply").find("truncated"), std::string::npos);
}

TEST(MeshIoErrors, TruncatedStlAndVtp) {
  ScratchDir dir;
  const Mesh m = icosphere(10, 6).mesh;
  write_mesh(m, dir / "a.stl");
  const std::string stl = read_file(dir / "a.stl");
  write_file(dir / "cut.stl", stl.substr(0, stl.size() / 2));
  EXPECT_NE(read_error(dir / "cut.stl").find("truncated"), std::string::npos);
  write_mesh(m, dir / "a.vtp");
  const std::string vtp = read_file(dir / "a.vtp");
  write_file(dir / "cut.vtp", vtp.substr(0, vtp.size() / 2));
  read_error(dir / "cut.vtp");
}

TEST(MeshIoErrors, OffTruncated) {
  ScratchDir dir;
  write_file(dir / "t.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n");
  EXPECT_NE(read_error(dir / "t.off").find("truncated"), std::string::npos);
}

}  // namespace
}  // namespace cranio::test
