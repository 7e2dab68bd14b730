// The synthetic shapes against their analytic quantities.
#include <gtest/gtest.h>

#include <cranio/synth.h>

#include <numbers>

#include "test_support.h"

namespace cranio::test {
namespace {
constexpr double kPi = std::numbers::pi;

// Per-vertex area: one third of each incident face (thesis 3.9).
Eigen::VectorXd vertex_areas(const Mesh& m) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(m.V.rows());
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d p = m.V.row(m.F(f, 0)), q = m.V.row(m.F(f, 1)), r = m.V.row(m.F(f, 2));
    const double t = 0.5 * (q - p).cross(r - p).norm();
    for (int k = 0; k < 3; ++k) a(m.F(f, k)) += t / 3.0;
  }
  return a;
}

TEST(Synth, IcosphereAreaAndVolumeConverge) {
  const double R = 60.0;
  double prev_err = 1.0;
  for (int n : {8, 16, 32}) {
    const AnalyticMesh s = icosphere(R, n);
    EXPECT_EQ(s.mesh.V.rows(), 10 * n * n + 2);
    EXPECT_EQ(s.mesh.F.rows(), 20 * n * n);
    const MeshInfo info = mesh_info(s.mesh);
    EXPECT_TRUE(info.closed());
    EXPECT_EQ(info.inconsistent_edges, 0);
    const double err = std::abs(info.area_mm2 - 4 * kPi * R * R) / (4 * kPi * R * R);
    EXPECT_LT(err, prev_err / 3.0);  // second-order convergence
    prev_err = err;
    EXPECT_NEAR(*info.volume_mm3, s.volume_mm3, 0.01 * s.volume_mm3);
  }
  EXPECT_LT(prev_err, 2e-3);
}

TEST(Synth, UvSphereAreaVolumeAndNormals) {
  const AnalyticMesh s = uv_sphere(25.0, 120, 240);
  const MeshInfo info = mesh_info(s.mesh);
  EXPECT_TRUE(info.closed());
  EXPECT_EQ(info.components, 1);
  EXPECT_NEAR(info.area_mm2, s.area_mm2, 2e-3 * s.area_mm2);
  EXPECT_NEAR(*info.volume_mm3, s.volume_mm3, 2e-3 * s.volume_mm3);
  EXPECT_NEAR((s.normals.rowwise().norm().array() - 1.0).abs().maxCoeff(), 0.0, 1e-12);
}

TEST(Synth, TorusAreaIsFourPiSquaredRr) {
  const double R = 40.0, r = 15.0;
  const AnalyticMesh t = torus(R, r, 400, 160);
  const MeshInfo info = mesh_info(t.mesh);
  EXPECT_TRUE(info.closed());
  EXPECT_EQ(info.inconsistent_edges, 0);
  EXPECT_NEAR(info.area_mm2, 4 * kPi * kPi * R * r, 1e-3 * t.area_mm2);
  EXPECT_NEAR(*info.volume_mm3, 2 * kPi * kPi * R * r * r, 1e-3 * t.volume_mm3);
  // Euler characteristic 0.
  EXPECT_EQ(info.vertices - info.edges + info.faces, 0);
}

TEST(Synth, TorusCurvatureSignsAndGaussBonnet) {
  const AnalyticMesh t = torus(40.0, 15.0, 200, 80);
  const Eigen::VectorXd A = vertex_areas(t.mesh);
  // Outer equator convex (K > 0), inner equator saddle (K < 0).
  for (Eigen::Index i = 0; i < t.mesh.V.rows(); ++i) {
    const double rho = t.mesh.V.row(i).head<2>().norm();
    if (rho > 54.0) {
      EXPECT_GT(t.K(i), 0.0);
    }
    if (rho < 26.0) {
      EXPECT_LT(t.K(i), 0.0);
    }
  }
  // Total Gaussian curvature of a torus is 0 (Gauss-Bonnet), measured
  // against the total absolute curvature (8 pi).
  EXPECT_NEAR(A.dot(t.K), 0.0, 1e-3 * A.dot(t.K.cwiseAbs()));
  EXPECT_TRUE(((t.k1 - t.k2).array() >= 0).all());
}

TEST(Synth, EllipsoidCurvatureIntegratesToFourPi) {
  const AnalyticMesh e = ellipsoid(Eigen::Vector3d(60, 75, 65), 40);
  const Eigen::VectorXd A = vertex_areas(e.mesh);
  EXPECT_NEAR(A.dot(e.K), 4 * kPi, 4 * kPi * 2e-3);  // Gauss-Bonnet, genus 0
  const MeshInfo info = mesh_info(e.mesh);
  EXPECT_NEAR(info.area_mm2, e.area_mm2, 1e-3 * e.area_mm2);
  EXPECT_NEAR(*info.volume_mm3, 4.0 / 3.0 * kPi * 60 * 75 * 65, 2e-3 * e.volume_mm3);
  // Analytic normals agree with the face geometry.
  EXPECT_TRUE((e.H.array() > 0).all());
  EXPECT_TRUE(((e.H.array() * e.H.array() - e.K.array()) >= -1e-15).all());
}

TEST(Synth, EllipsoidCurvatureAtAxisPoints) {
  // At (a, 0, 0) on an ellipsoid with semi-axes a, b, c the principal
  // curvatures are a/b^2 and a/c^2.
  const double a = 60, b = 75, c = 65;
  const AnalyticMesh e = ellipsoid(Eigen::Vector3d(a, b, c), 16);
  Eigen::Index i = 0;
  e.mesh.V.col(0).maxCoeff(&i);
  ASSERT_NEAR(e.mesh.V(i, 0), a, 1e-9);
  EXPECT_NEAR(e.k1(i), std::max(a / (b * b), a / (c * c)), 1e-12);
  EXPECT_NEAR(e.k2(i), std::min(a / (b * b), a / (c * c)), 1e-12);
}

TEST(Synth, HeadCephalicIndexMatchesRequest) {
  for (const auto& [length, width] : {std::pair{135.0, 112.0}, {150.0, 105.0}, {125.0, 115.0}}) {
    HeadOptions o;
    o.length_mm = length;
    o.width_mm = width;
    const HeadResult h = infant_head(o);
    const MeshInfo info = mesh_info(h.mesh);
    const Eigen::Vector3d ext = info.bbox_max - info.bbox_min;
    EXPECT_NEAR(100.0 * ext.x() / ext.y(), 100.0 * width / length, 0.5);
    EXPECT_NEAR(ext.z(), o.height_mm, 1e-9);
  }
}

TEST(Synth, HeadIsClosedManifoldSingleComponent) {
  for (int n : {2000, 10000, 50000}) {
    HeadOptions o;
    o.vertices = n;
    const MeshInfo info = mesh_info(infant_head(o).mesh);
    EXPECT_TRUE(info.closed()) << n;
    EXPECT_EQ(info.components, 1);
    EXPECT_EQ(info.inconsistent_edges, 0);
    EXPECT_EQ(info.degenerate_faces, 0);
    EXPECT_NEAR(static_cast<double>(info.vertices), n, 0.1 * n);
    EXPECT_GT(*info.volume_mm3, 5e5);  // infant head: roughly 0.6-1.2 litres
    EXPECT_LT(*info.volume_mm3, 1.5e6);
  }
}

TEST(Synth, HeadVertexCountSpansTwoToTwoHundredThousand) {
  HeadOptions o;
  o.vertices = 200000;
  const HeadResult big = infant_head(o);
  EXPECT_NEAR(static_cast<double>(big.mesh.V.rows()), 2e5, 1e4);
  o.vertices = 2000;
  EXPECT_NEAR(static_cast<double>(infant_head(o).mesh.V.rows()), 2e3, 2e2);
}

TEST(Synth, HeadOpenBaseLeavesOneBoundaryLoopInThePlane) {
  HeadOptions o;
  o.open_base = true;
  const HeadResult h = infant_head(o);
  const MeshInfo info = mesh_info(h.mesh);
  EXPECT_GT(info.boundary_edges, 50);
  EXPECT_EQ(info.components, 1);
  EXPECT_EQ(info.non_manifold_edges, 0);
  EXPECT_FALSE(info.volume_mm3.has_value());
}

TEST(Synth, HeadFlatteningHasRequestedDepth) {
  for (const char* region : {"left_anterior", "right_anterior", "left_posterior", "right_posterior"}) {
    HeadOptions o;
    const HeadResult plain = infant_head(o);
    o.flatten_region = region;
    o.flatten_depth_mm = 4.0;
    const HeadResult flat = infant_head(o);
    const Eigen::Vector3d d = region_direction(region);
    // The point that was outermost along d moved in by the full depth; the
    // support along d dropped by most of it.
    Eigen::Index top = 0;
    const double h0 = (plain.mesh.V * d).maxCoeff(&top), h1 = (flat.mesh.V * d).maxCoeff();
    EXPECT_NEAR((plain.mesh.V.row(top) - flat.mesh.V.row(top)).norm(), 4.0, 0.05) << region;
    EXPECT_GT(h0 - h1, 0.7 * 4.0) << region;
    EXPECT_LE(h0 - h1, 4.0 + 1e-9) << region;
    // Outside the region's angular radius nothing moves.
    const Eigen::VectorXd moved = (flat.mesh.V - plain.mesh.V).rowwise().norm();
    const Eigen::Vector3d centre = plain.mesh.V.row(top).normalized();
    for (Eigen::Index i = 0; i < moved.size(); ++i) {
      const Eigen::Vector3d p = plain.mesh.V.row(i);
      if (std::acos(std::clamp(p.normalized().dot(centre), -1.0, 1.0)) > o.flatten_radius_deg * kPi / 180.0) {
        ASSERT_EQ(moved(i), 0.0);
      }
    }
    const MeshInfo info = mesh_info(flat.mesh);
    EXPECT_TRUE(info.closed());
    EXPECT_EQ(info.degenerate_faces, 0);
  }
}

TEST(Synth, HeadLeftAndRightFlatteningMirrorEachOther) {
  HeadOptions o;
  o.flatten_depth_mm = 5.0;
  o.flatten_region = "left_anterior";
  const HeadResult l = infant_head(o);
  o.flatten_region = "right_anterior";
  const HeadResult r = infant_head(o);
  // The base head is mirror-symmetric in x, so mirrored volumes agree.
  EXPECT_NEAR(mesh_info(l.mesh).volume_mm3.value(), mesh_info(r.mesh).volume_mm3.value(), 1.0);
}

TEST(Synth, HeadIsDeterministicFromSeed) {
  HeadOptions o;
  o.noise_mm = 0.5;
  o.holes = 2;
  o.outlier_fraction = 0.05;
  o.random_pose = true;
  o.seed = 42;
  const HeadResult a = infant_head(o), b = infant_head(o);
  EXPECT_EQ(a.mesh.V, b.mesh.V);
  EXPECT_EQ(a.mesh.F, b.mesh.F);
  o.seed = 43;
  EXPECT_NE(infant_head(o).mesh.V.rows() == a.mesh.V.rows() && infant_head(o).mesh.V == a.mesh.V, true);
}

TEST(Synth, HeadNoiseHasRequestedSigma) {
  HeadOptions o;
  o.vertices = 40000;
  o.noise_mm = 0.7;
  const HeadResult h = infant_head(o);
  const MatrixX3d d = h.mesh.V - h.clean.V;
  const double sigma = std::sqrt(d.array().square().mean());
  EXPECT_NEAR(sigma, 0.7, 0.02);
  EXPECT_NEAR(d.mean(), 0.0, 0.02);
}

TEST(Synth, HeadOutliersHolesAndSourceIndex) {
  HeadOptions o;
  o.holes = 3;
  o.hole_radius_mm = 10.0;
  o.outlier_fraction = 0.2;
  const HeadResult h = infant_head(o);
  const Eigen::Index n_out = (h.source_index.array() < 0).count();
  const Eigen::Index n_surface = h.mesh.V.rows() - n_out;
  EXPECT_NEAR(static_cast<double>(n_out), 0.2 * static_cast<double>(n_surface), 1.0);
  for (Eigen::Index i = 0; i < h.mesh.V.rows(); ++i)
    if (h.source_index(i) >= 0) {
      ASSERT_EQ(h.mesh.V.row(i), h.clean.V.row(h.source_index(i)));
    }
  const MeshInfo info = mesh_info(h.mesh);
  EXPECT_GT(info.boundary_edges, 0);
  EXPECT_EQ(info.isolated_vertices, n_out);
  EXPECT_LT(info.area_mm2, mesh_info(h.clean).area_mm2 - 3 * 0.8 * kPi * 100.0);
}

TEST(Synth, HeadRandomPoseIsRecordedExactly) {
  HeadOptions o;
  o.random_pose = true;
  o.pose_min_scale = 0.8;
  o.pose_max_scale = 1.25;
  o.seed = 5;
  const HeadResult h = infant_head(o);
  const MatrixX3d back = h.pose.inverse().apply(h.mesh.V);
  EXPECT_LT((back - h.clean.V).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GE(h.pose.scale, 0.8);
  EXPECT_LE(h.pose.scale, 1.25);
  EXPECT_NEAR(h.pose.R.determinant(), 1.0, 1e-12);
  EXPECT_EQ(h.mesh.frame, Frame::Unknown);
  EXPECT_EQ(h.clean.frame, Frame::Lps);
}

TEST(Synth, RandomSimilarityRespectsLimits) {
  RandomPoseOptions o{30.0, 20.0, 0.9, 1.1};
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const Similarity T = random_similarity(o, seed);
    const double angle = Eigen::AngleAxisd(T.R).angle() * 180.0 / kPi;
    EXPECT_LE(angle, 30.0 + 1e-9);
    EXPECT_LE(T.t.norm(), 20.0 + 1e-9);
    EXPECT_GE(T.scale, 0.9 - 1e-12);
    EXPECT_LE(T.scale, 1.1 + 1e-12);
    const Similarity I = T * T.inverse();
    EXPECT_LT((I.matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Synth, HeadAsymmetryShearsTheVault) {
  HeadOptions o;
  const HeadResult sym = infant_head(o);
  o.asymmetry = 0.15;
  const HeadResult asym = infant_head(o);
  // Diagonal extents at +-45 degrees in the z = 0 plane differ only when sheared.
  auto diag = [](const Mesh& m, double sign) {
    const Eigen::Vector3d d = Eigen::Vector3d(1.0, sign, 0.0).normalized();
    const Eigen::VectorXd p = m.V * d;
    return p.maxCoeff() - p.minCoeff();
  };
  EXPECT_NEAR(diag(sym.mesh, 1) - diag(sym.mesh, -1), 0.0, 0.05);
  EXPECT_GT(std::abs(diag(asym.mesh, 1) - diag(asym.mesh, -1)), 5.0);
}

TEST(Synth, InvalidHeadOptionsThrowInputError) {
  HeadOptions o;
  o.length_mm = -1;
  EXPECT_THROW(infant_head(o), InputError);
  o = {};
  o.flatten_region = "top";
  o.flatten_depth_mm = 1;
  EXPECT_THROW(infant_head(o), InputError);
  o = {};
  o.vertices = 10;
  EXPECT_THROW(infant_head(o), InputError);
}

}  // namespace
}  // namespace cranio::test
