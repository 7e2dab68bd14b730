// mesh_info against meshes whose answers are known by construction.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/synth.h>

#include <numbers>

#include "test_support.h"

namespace cranio::test {
namespace {

TEST(MeshInfo, ClosedCube) {
  const MeshInfo info = mesh_info(unit_cube());
  EXPECT_EQ(info.vertices, 8);
  EXPECT_EQ(info.faces, 12);
  EXPECT_EQ(info.edges, 18);
  EXPECT_EQ(info.components, 1);
  EXPECT_EQ(info.boundary_edges, 0);
  EXPECT_EQ(info.non_manifold_edges, 0);
  EXPECT_EQ(info.degenerate_faces, 0);
  EXPECT_EQ(info.inconsistent_edges, 0);
  EXPECT_DOUBLE_EQ(info.area_mm2, 6.0);
  ASSERT_TRUE(info.volume_mm3);
  EXPECT_NEAR(*info.volume_mm3, 1.0, 1e-12);
  EXPECT_EQ(info.bbox_min, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(info.bbox_max, Eigen::Vector3d(1, 1, 1));
}

TEST(MeshInfo, OpenMeshHasBoundaryAndNoVolume) {
  Mesh m = unit_cube();
  m.F.conservativeResize(10, 3);  // drop the two faces of the left side
  const MeshInfo info = mesh_info(m);
  EXPECT_EQ(info.boundary_edges, 4);
  EXPECT_FALSE(info.volume_mm3.has_value());
  EXPECT_FALSE(info.closed());
}

TEST(MeshInfo, NonManifoldEdgeIsCounted) {
  Mesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  m.F.resize(3, 3);
  m.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;  // edge 0-1 has three faces
  const MeshInfo info = mesh_info(m);
  EXPECT_EQ(info.non_manifold_edges, 1);
  EXPECT_EQ(info.boundary_edges, 6);
  EXPECT_FALSE(info.volume_mm3.has_value());
}

TEST(MeshInfo, DegenerateFaces) {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0;  // 0, 1, 2 collinear
  m.F.resize(3, 3);
  m.F << 0, 1, 3, 0, 1, 2, 1, 1, 3;  // good, zero area, repeated index
  EXPECT_EQ(mesh_info(m).degenerate_faces, 2);
}

TEST(MeshInfo, ComponentsAndIsolatedVertices) {
  Mesh a = unit_cube();
  Mesh two;
  two.V.resize(17, 3);
  two.V.topRows(8) = a.V;
  two.V.middleRows(8, 8) = a.V.array() + 5.0;
  two.V.row(16) << 9, 9, 9;  // used by no face
  two.F.resize(24, 3);
  two.F.topRows(12) = a.F;
  two.F.bottomRows(12) = a.F.array() + 8;
  const MeshInfo info = mesh_info(two);
  EXPECT_EQ(info.components, 2);
  EXPECT_EQ(info.isolated_vertices, 1);
  EXPECT_NEAR(info.volume_mm3.value(), 2.0, 1e-12);
}

TEST(MeshInfo, InconsistentOrientationIsDetectedAndVolumeWithheld) {
  Mesh m = unit_cube();
  std::swap(m.F(0, 1), m.F(0, 2));  // flip one face
  const MeshInfo info = mesh_info(m);
  EXPECT_EQ(info.inconsistent_edges, 3);
  EXPECT_FALSE(info.volume_mm3.has_value());
}

TEST(MeshInfo, VolumeIsTranslationInvariant) {
  const Mesh s = icosphere(30.0, 10).mesh;
  Similarity far;
  far.t = Eigen::Vector3d(1e5, -2e5, 3e5);
  EXPECT_NEAR(mesh_info(transformed(s, far)).volume_mm3.value(), mesh_info(s).volume_mm3.value(), 1e-6);
}

TEST(MeshInfo, InfantTemplateFacts) {
  if (!has_shared_data()) GTEST_SKIP() << "shared data not present";
  const MeshInfo info = mesh_info(read_mesh(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp"));
  EXPECT_EQ(info.vertices, 14969);
  EXPECT_EQ(info.faces, 29550);
  EXPECT_EQ(info.components, 1);
  EXPECT_EQ(info.boundary_edges, 380);
  EXPECT_EQ(info.non_manifold_edges, 0);
  EXPECT_FALSE(info.volume_mm3.has_value());
}

}  // namespace
}  // namespace cranio::test
