// The surface stage's mesh operations on shapes with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <numbers>
#include <vector>

#include <cranio/core.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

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
  EXPECT_TRUE(r.repaired);
  EXPECT_EQ(out.F.rows(), 8);
}

// The faces of a mesh as sorted coordinate triples: equal whatever the
// vertex numbering.
std::vector<std::array<double, 9>> face_set(const Mesh& m) {
  std::vector<std::array<double, 9>> out;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    std::array<std::array<double, 3>, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = {m.V(m.F(f, k), 0), m.V(m.F(f, k), 1), m.V(m.F(f, k), 2)};
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());  // keeps the orientation
    out.push_back({c[0][0], c[0][1], c[0][2], c[1][0], c[1][1], c[1][2], c[2][0], c[2][1], c[2][2]});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// An already clean manifold skips CGAL's soup repair; the result is the one
// the repair gives (forced here by a reversed duplicate face, which it drops).
TEST(Cleanup, ACleanManifoldSkipsTheRepairAndEndsAsTheRepairWould) {
  Mesh small = icosphere(5.0, 2).mesh;
  small.V.rowwise() += Eigen::RowVector3d(200, 0, 0);
  Mesh clean = concat(icosphere(50.0, 8).mesh, small);
  clean.V.conservativeResize(clean.V.rows() + 1, 3);  // an isolated vertex
  clean.V.row(clean.V.rows() - 1) = Eigen::RowVector3d(0, 0, 500);
  Mesh forced = clean;
  forced.F.conservativeResize(forced.F.rows() + 1, 3);
  forced.F.row(forced.F.rows() - 1) = clean.F.row(3).reverse();
  CleanupReport fast, repaired;
  const Mesh a = cleanup_mesh(clean, {}, &fast);
  const Mesh b = cleanup_mesh(forced, {}, &repaired);
  EXPECT_FALSE(fast.repaired);
  EXPECT_TRUE(repaired.repaired);
  EXPECT_EQ(face_set(a), face_set(b));
  EXPECT_EQ(a.V.rows(), b.V.rows());
  EXPECT_EQ(fast.components_removed, 1);
  EXPECT_EQ(fast.component_faces_removed, small.F.rows());
  EXPECT_EQ(fast.isolated_vertices_removed, 1);
  EXPECT_EQ(repaired.components_removed, 1);
  // Kept vertices keep their order.
  EXPECT_TRUE(a.V.isApprox(clean.V.topRows(a.V.rows())));
}

// Anything the repair might change sends the mesh to it.
TEST(Cleanup, EveryDefectTheRepairFixesIsNotTakenForClean) {
  const Mesh sphere = icosphere(50.0, 6).mesh;
  std::vector<std::pair<std::string, Mesh>> cases;
  Mesh m = sphere;
  m.V.row(m.F(0, 2)) = 0.5 * (m.V.row(m.F(0, 0)) + m.V.row(m.F(0, 1)));  // a zero-area face
  cases.emplace_back("collinear face", m);
  m = sphere;
  m.F.row(5) = sphere.F.row(5).reverse().eval();  // one face turned over
  cases.emplace_back("flipped face", m);
  m = sphere;
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) = m.V.row(0);  // two vertices at one point
  m.F(0, 0) = static_cast<int>(m.V.rows() - 1);
  cases.emplace_back("duplicate point", m);
  m = sphere;
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) = Eigen::RowVector3d(0, 0, 0);
  m.F.conservativeResize(m.F.rows() + 1, 3);
  m.F.row(m.F.rows() - 1) << sphere.F(0, 0), sphere.F(0, 1),
      static_cast<int>(m.V.rows() - 1);  // a third face on an edge
  cases.emplace_back("edge in three faces", m);
  for (const auto& [name, mesh] : cases) {
    CleanupReport r;
    (void)cleanup_mesh(mesh, {}, &r);
    EXPECT_TRUE(r.repaired) << name;
  }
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

// A head with neck and shoulders cut by the scanner's field of view, as a
// real T1 MRI's skin is: the vertex farthest from the centroid lies on the
// shoulders' open rim, where the outward normal (up) faces the centroid.
// The enclosed volume's sign decides, not that vertex.
Mesh ring_strip(const std::vector<Eigen::Vector2d>& profile, int n) {  // (radius, z) from top to bottom
  Mesh m;
  const int rings = static_cast<int>(profile.size());
  m.V.resize(n * rings, 3);
  for (int k = 0; k < rings; ++k)
    for (int i = 0; i < n; ++i) {
      const double t = 2.0 * std::numbers::pi * i / n;
      m.V.row(k * n + i) << profile[k].x() * std::cos(t), profile[k].x() * std::sin(t), profile[k].y();
    }
  m.F.resize(2 * n * (rings - 1), 3);
  for (int k = 0; k + 1 < rings; ++k)
    for (int i = 0; i < n; ++i) {
      const int a = k * n + i, b = k * n + (i + 1) % n, c = a + n, d = b + n;
      m.F.row(2 * (k * n + i)) << a, c, b;  // outward: away from the axis on the neck, up on the shoulders
      m.F.row(2 * (k * n + i) + 1) << b, c, d;
    }
  return m;
}

TEST(OrientOutward, FlipsAnInwardHeadWithShouldersCutByTheFieldOfView) {
  const Mesh head = crop_by_plane(icosphere(50.0, 30).mesh, Eigen::Vector3d(0, 0, -30), Eigen::Vector3d(0, 0, 1));
  std::vector<Eigen::Vector2d> profile;
  for (int k = 0; k <= 7; ++k) profile.emplace_back(40.0, -30.0 - 10.0 * k);  // the neck, down to z = -100
  for (int k = 1; k <= 6; ++k) profile.emplace_back(40.0 + 2.5 * k, -100.0);  // the shoulders' top, out to r = 55
  const Mesh body = ring_strip(profile, 32);
  Mesh m;
  m.V.resize(head.V.rows() + body.V.rows(), 3);
  m.V << head.V, body.V;
  m.F.resize(head.F.rows() + body.F.rows(), 3);
  m.F << head.F, (body.F.array() + static_cast<int>(head.V.rows())).matrix();
  // Outward: the crown's face points up.
  Eigen::Index crown = 0;
  m.V.col(2).maxCoeff(&crown);
  const auto crown_up = [&](const Mesh& x) {
    for (Eigen::Index f = 0; f < x.F.rows(); ++f)
      if (x.F(f, 0) == crown || x.F(f, 1) == crown || x.F(f, 2) == crown)
        return (x.V.row(x.F(f, 1)) - x.V.row(x.F(f, 0))).cross(x.V.row(x.F(f, 2)) - x.V.row(x.F(f, 0))).z() > 0.0;
    return false;
  };
  ASSERT_TRUE(crown_up(m));
  Mesh inward = m;
  inward.F.col(1).swap(inward.F.col(2));
  ASSERT_FALSE(crown_up(inward));
  orient_outward(inward);
  EXPECT_TRUE(crown_up(inward));
  orient_outward(m);
  EXPECT_TRUE(crown_up(m));  // an outward mesh stays as it is
}

}  // namespace
}  // namespace cranio
