// Per-vertex features against analytic ground truth (issue 5, acceptance 1).
#include <gtest/gtest.h>

#include <numbers>

#include <cranio/surface.h>
#include <cranio/synth.h>

#include <random>

#include "test_support.h"

namespace cranio::test {
namespace {

double relative_rms(const Eigen::VectorXd& est, const Eigen::VectorXd& truth) {
  return std::sqrt((est - truth).squaredNorm() / truth.squaredNorm());
}

AnalyticMesh with_noise(AnalyticMesh m, double fraction_of_edge, std::uint64_t seed) {
  const double edge = mesh_info(m.mesh).mean_edge_length_mm;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, fraction_of_edge * edge);
  for (Eigen::Index i = 0; i < m.mesh.V.rows(); ++i)
    for (int c = 0; c < 3; ++c) m.mesh.V(i, c) += n(rng);
  return m;
}

struct Shape {
  const char* name;
  AnalyticMesh mesh;
};

std::vector<Shape> shapes() {
  return {{"sphere R60", icosphere(60.0, 32)},
          {"ellipsoid 60x75x65", ellipsoid(Eigen::Vector3d(60, 75, 65), 32)},
          {"torus R40 r15", torus(40.0, 15.0, 160, 64)}};
}

TEST(Features, NormalsAreasMatchAnalyticSphere) {
  const AnalyticMesh s = icosphere(60.0, 32);
  const MeshFeatures f = compute_features(s.mesh);
  EXPECT_NEAR(f.total_area_mm2, mesh_info(s.mesh).area_mm2, 1e-9);
  EXPECT_NEAR(f.vertex_area.sum(), f.total_area_mm2, 1e-6);
  // Unweighted vertex normals of a geodesic sphere are within 0.1 degree of
  // the radial direction.
  const Eigen::VectorXd dots = (f.vertex_normals.array() * s.normals.array()).rowwise().sum();
  EXPECT_GT(dots.minCoeff(), std::cos(0.1 * std::numbers::pi / 180));
}

TEST(Features, JetCurvatureCleanMeshes) {
  for (const auto& [name, m] : shapes()) {
    const MeshFeatures f = compute_features(m.mesh);
    EXPECT_LE(relative_rms(f.H, m.H), 0.01) << name;  // docs/features.md: at most 0.91 %
    EXPECT_LE(relative_rms(f.K, m.K), 0.01) << name;  // at most 0.85 %
    EXPECT_LE(relative_rms(f.k1, m.k1), 0.02) << name;
  }
}

TEST(Features, JetCurvatureNoisyMeshes) {
  for (const auto& [name, m] : shapes()) {
    const AnalyticMesh noisy = with_noise(m, 0.05, 3);
    const MeshFeatures f = compute_features(noisy.mesh);
    EXPECT_LE(relative_rms(f.H, m.H), 0.05) << name;  // docs/features.md: at most 4.1 %
    EXPECT_LE(relative_rms(f.K, m.K), 0.07) << name;  // at most 6.1 %
  }
}

TEST(Features, TorusSaddleSign) {
  const AnalyticMesh t = torus(40.0, 15.0, 160, 64);
  for (auto method : {CurvatureMethod::Jet, CurvatureMethod::OneRing}) {
    FeatureOptions o;
    o.curvature = method;
    const MeshFeatures f = compute_features(t.mesh, o);
    Eigen::Index checked = 0, wrong = 0;
    for (Eigen::Index i = 0; i < t.mesh.V.rows(); ++i)
      if (std::abs(t.K(i)) > 0.3 * t.K.cwiseAbs().maxCoeff()) {
        ++checked;
        if ((f.K(i) > 0) != (t.K(i) > 0)) ++wrong;
      }
    EXPECT_GT(checked, 1000);
    EXPECT_EQ(wrong, 0);
  }
}

TEST(Features, OneRingIsAccurateOnCleanButNotNoisyMeshes) {
  // The reason jet fitting is the default: one-ring operators are fine on
  // clean meshes and blow up under small vertex noise.
  FeatureOptions o;
  o.curvature = CurvatureMethod::OneRing;
  const AnalyticMesh s = icosphere(60.0, 32);
  EXPECT_LE(relative_rms(compute_features(s.mesh, o).H, s.H), 0.01);
  const MeshFeatures noisy = compute_features(with_noise(s, 0.05, 3).mesh, o);
  EXPECT_GT(relative_rms(noisy.H, s.H), 0.1);
}

TEST(Features, CurvatureIsInvariantToRigidMotionAndScalesInversely) {
  const AnalyticMesh e = ellipsoid(Eigen::Vector3d(60, 75, 65), 20);
  const MeshFeatures f0 = compute_features(e.mesh);
  const Similarity T = random_similarity({45.0, 50.0, 2.0, 2.0}, 3);
  const MeshFeatures f1 = compute_features(transformed(e.mesh, T));
  EXPECT_LE(relative_rms(f1.H * T.scale, f0.H), 1e-6);
  EXPECT_LE(relative_rms(f1.K * T.scale * T.scale, f0.K), 1e-6);
}

TEST(Features, BadInput) {
  Mesh empty;
  empty.V = MatrixX3d::Zero(3, 3);
  EXPECT_THROW(compute_features(empty), InputError);
  EXPECT_THROW(compute_features(icosphere(10, 2).mesh), InputError);  // 42 vertices < 120 neighbours
  FeatureOptions o;
  o.jet_degree = 7;
  EXPECT_THROW(compute_features(icosphere(10, 8).mesh, o), InputError);
}

}  // namespace
}  // namespace cranio::test
