// The surface stage's mesh operations on shapes with known answers.
#include <gtest/gtest.h>

#include <numbers>

#include <cranio/core.h>
#include <cranio/fixtures.h>
#include <cranio/surface.h>

#include "ct_cases.h"

namespace cranio {
namespace {

Mesh concat(const Mesh& a, const Mesh& b) {
  Mesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<int>(a.V.rows())).matrix();
  return m;
}

TEST(Cleanup, KeepsTheLargestComponentAndDropsDegenerateAndIsolated) {
  Mesh big = icosphere(50.0, 8).mesh;
  Mesh small = icosphere(5.0, 2).mesh;
  small.V.rowwise() += Eigen::RowVector3d(200, 0, 0);
  Mesh m = concat(big, small);
  // A repeated-vertex face and an isolated vertex.
  m.F.conservativeResize(m.F.rows() + 1, 3);
  m.F.row(m.F.rows() - 1) = Eigen::RowVector3i(0, 0, 1);
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) = Eigen::RowVector3d(0, 0, 500);
  CleanupReport r;
  const Mesh out = cleanup_mesh(m, {}, &r);
  EXPECT_EQ(out.F.rows(), big.F.rows());
  EXPECT_EQ(out.V.rows(), big.V.rows());
  EXPECT_EQ(r.components_removed, 1);
  EXPECT_GE(r.degenerate_faces_removed, 1);
  EXPECT_TRUE(mesh_info(out).closed());
}

TEST(Cleanup, SplitsANonManifoldVertex) {
  // Two tetrahedra sharing one vertex (a pinch).
  Mesh m;
  m.V.resize(7, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  m.F.resize(8, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6;
  EXPECT_EQ(test::non_manifold_vertices(m), 1);
  CleanupOptions o;
  o.keep_largest_component = false;
  o.min_component_fraction = 0.0;
  CleanupReport r;
  const Mesh out = cleanup_mesh(m, o, &r);
  EXPECT_EQ(test::non_manifold_vertices(out), 0);
  EXPECT_EQ(r.non_manifold_vertices_split, 1);
  EXPECT_EQ(out.F.rows(), 8);
}

// Inner layers go, the outer skin stays whole.
TEST(OuterShell, KeepsTheOuterOfTwoNestedSpheres) {
  const Mesh outer = icosphere(80.0, 20).mesh;
  const Mesh m = concat(outer, icosphere(74.0, 20).mesh);
  OuterShellReport r;
  const Mesh out = outer_shell(m, {}, &r);
  EXPECT_EQ(out.F.rows(), outer.F.rows());
  for (Eigen::Index v = 0; v < out.V.rows(); ++v) EXPECT_NEAR(out.V.row(v).norm(), 80.0, 1e-9);
}

// A dimple 2 mm deep survives even where ambient occlusion darkens it.
TEST(OuterShell, ShallowConcavitiesAreKept) {
  AnalyticMesh s = icosphere(60.0, 40);
  Mesh m = s.mesh;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    const Eigen::Vector3d n = m.V.row(v).normalized();
    const double ang = std::acos(std::clamp(n.z(), -1.0, 1.0));
    if (ang < 0.15)
      m.V.row(v) =
          (60.0 - 2.0 * std::cos(ang / 0.15 * std::numbers::pi / 2) * std::cos(ang / 0.15 * std::numbers::pi / 2)) * n;
  }
  const Mesh out = outer_shell(m);
  EXPECT_EQ(out.F.rows(), m.F.rows());
}

TEST(Decimation, HitsTheTargetAndStaysManifold) {
  HeadOptions o;
  o.vertices = 40000;
  const Mesh m = infant_head(o).mesh;
  DecimationOptions d;
  d.target_vertices = 8000;
  const Mesh out = decimate_mesh(m, d);
  const MeshInfo info = mesh_info(out);
  EXPECT_NEAR(static_cast<double>(out.V.rows()), 8000.0, 400.0);
  EXPECT_EQ(info.non_manifold_edges, 0);
  EXPECT_EQ(test::non_manifold_vertices(out), 0);
  EXPECT_EQ(info.components, 1);
  // The shape is kept: every vertex stays within 0.5 mm of the original surface.
  const test::SurfaceDistance to_m(m);
  double worst = 0.0;
  for (Eigen::Index v = 0; v < out.V.rows(); ++v) worst = std::max(worst, to_m(out.V.row(v)));
  EXPECT_LE(worst, 0.5);
}

TEST(Smoothing, TaubinKeepsTheSizeLaplacianShrinks) {
  AnalyticMesh s = icosphere(50.0, 20);
  SmoothingOptions lap;
  lap.method = SmoothingMethod::Laplacian;
  lap.iterations = 50;
  SmoothingOptions taubin = lap;
  taubin.method = SmoothingMethod::Taubin;
  SmoothingOptions ws;
  const double r_lap = smooth_mesh(s.mesh, lap).V.rowwise().norm().mean();
  const double r_taubin = smooth_mesh(s.mesh, taubin).V.rowwise().norm().mean();
  const double r_ws = smooth_mesh(s.mesh, ws).V.rowwise().norm().mean();
  // 50 umbrella steps shrink the sphere by millimetres; Taubin and windowed
  // sinc stay within 0.3 %.
  EXPECT_LT(r_lap, 49.0) << r_lap;
  EXPECT_NEAR(r_taubin, 50.0, 0.15);
  EXPECT_NEAR(r_ws, 50.0, 0.1);
}

TEST(OrientOutward, FlipsAnInwardMesh) {
  Mesh m = icosphere(10.0, 4).mesh;
  m.F.col(1).swap(m.F.col(2));
  orient_outward(m);
  EXPECT_GT(*mesh_info(m).volume_mm3, 0.0);
}

}  // namespace
}  // namespace cranio
