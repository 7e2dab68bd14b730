// The comparison framework's formulas and scores against known answers.
#include <gtest/gtest.h>

#include <chrono>

#include <cranio/compare.h>
#include <cranio/fixtures.h>

#include <numbers>

#include "test_support.h"

namespace cranio::test {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Compare, FalseColourEndpoints) {
  EXPECT_EQ(false_color(0.0), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(false_color(0.5), Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(false_color(1.0), Eigen::Vector3d(1, 0, 0));
  EXPECT_TRUE(false_color(0.25).isApprox(Eigen::Vector3d(0, 0.5, 0.5)));
  EXPECT_TRUE(false_color(0.75).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
  EXPECT_EQ(false_color(-3.0), false_color(0.0));  // clamped
}

TEST(Compare, NormalisedCurvature) {
  // Positive curvature follows 3.11 exactly in both modes... for Clamp.
  EXPECT_DOUBLE_EQ(normalised_curvature(1.0 / 60, 40, NegativeCurvature::Clamp), 1 - std::exp(-40.0 / 60));
  EXPECT_EQ(normalised_curvature(-0.05, 40, NegativeCurvature::Clamp), 0.0);
  // Signed: flat is 0.5, symmetric, monotone, inside [0, 1] even for huge |K|.
  EXPECT_DOUBLE_EQ(normalised_curvature(0.0, 40, NegativeCurvature::Signed), 0.5);
  EXPECT_NEAR(normalised_curvature(0.02, 40, NegativeCurvature::Signed) - 0.5,
              0.5 - normalised_curvature(-0.02, 40, NegativeCurvature::Signed), 1e-15);
  double prev = -1;
  for (double k = -1.0; k <= 1.0; k += 0.01) {
    const double c = normalised_curvature(k, 40, NegativeCurvature::Signed);
    EXPECT_GE(c, 0.0);
    EXPECT_LE(c, 1.0);
    EXPECT_GE(c, prev);
    prev = c;
  }
}

TEST(Compare, CurvatureDifferenceGuards) {
  for (auto mode : {DifferenceDenominator::AbsSum, DifferenceDenominator::GuardedSum}) {
    EXPECT_EQ(curvature_difference(0.02, 0.02, 2.5, mode, 1e-4), 0.0);
    EXPECT_EQ(curvature_difference(0.0, 0.0, 2.5, mode, 1e-4), 0.0);
    // K(x) + K(y) = 0: finite, in [0, 1].
    const double d = curvature_difference(0.01, -0.01, 2.5, mode, 1e-4);
    EXPECT_TRUE(std::isfinite(d));
    EXPECT_GE(d, 0.0);
    EXPECT_LE(d, 1.0);
  }
  // Thesis formula where it is safe.
  EXPECT_DOUBLE_EQ(curvature_difference(0.03, 0.01, 2.5, DifferenceDenominator::GuardedSum, 1e-6),
                   1 - std::exp(-2.5 * 0.5));
  EXPECT_LE(curvature_difference(1.0, -1e-9, 2.5, DifferenceDenominator::AbsSum, 0), 1 - std::exp(-2.5) + 1e-12);
}

TEST(Compare, AzimuthElevationInHeadFrame) {
  auto ae = [](double x, double y, double z) {
    const auto [a, e] = azimuth_elevation(Eigen::Vector3d(x, y, z).normalized());
    return std::pair{a / kDeg, e / kDeg};
  };
  EXPECT_NEAR(ae(0, 0, 1).first, 90, 1e-12);    // anterior
  EXPECT_NEAR(ae(1, 0, 0).first, 0, 1e-12);     // left
  EXPECT_NEAR(ae(-1, 0, 0).first, 180, 1e-12);  // right
  EXPECT_NEAR(ae(0, 0, -1).first, -90, 1e-12);  // posterior
  EXPECT_NEAR(ae(0, 1, 1).second, 45, 1e-12);   // +y and forward
  // Head frame -> thesis frame: patient left becomes -x, superior becomes -y.
  EXPECT_EQ(head_to_thesis_frame(Eigen::Vector3d(1, 2, 3)), Eigen::Vector3d(-1, -2, 3));
  // LPS -> head: LPS anterior (-y) is head +z; LPS superior (+z) is head +y.
  const Similarity T = lps_to_head(Eigen::Vector3d(10, 20, 30));
  EXPECT_TRUE((T.R * Eigen::Vector3d(0, -1, 0)).isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_TRUE((T.R * Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_NEAR(T.R.determinant(), 1.0, 1e-15);
  EXPECT_TRUE(T.apply(Eigen::Vector3d(10, 20, 30)).isZero());
}

FlatnessScores scores_of(const HeadOptions& o) {
  const HeadResult h = infant_head(o);
  const Mesh head = transformed(h.mesh, lps_to_head(Eigen::Vector3d::Zero()));
  const MeshFeatures f = compute_features(head);
  return flatness_scores(f.vertex_normals, f.H, f.vertex_area);
}

HeadOptions flattened(const char* region, double depth) {
  HeadOptions o;
  o.vertices = 20000;
  o.flatten_region = region;
  o.flatten_depth_mm = depth;
  return o;
}

TEST(Compare, SymmetricHeadHasNoAsymmetry) {
  const FlatnessScores s = scores_of(flattened("none", 0));
  EXPECT_LE(std::abs(s.AS), 0.01);
  EXPECT_LE(std::abs(s.PAS), 0.01);
  EXPECT_GT(s.LAFS, 0);
}

// Flattening the left side gives a negative score that grows with depth;
// the mirrored flattening gives the same magnitude, positive (within 10 %).
void check_flattening(const char* left, const char* right, double FlatnessScores::*score) {
  double prev = 0.0;
  for (double d : {2.0, 4.0, 6.0}) {
    const double l = scores_of(flattened(left, d)).*score, r = scores_of(flattened(right, d)).*score;
    EXPECT_LT(l, 0.0) << left << " " << d;
    EXPECT_GT(std::abs(l), prev) << left << " " << d;
    prev = std::abs(l);
    EXPECT_GT(r, 0.0) << right << " " << d;
    EXPECT_NEAR(std::abs(r), std::abs(l), 0.1 * std::abs(l)) << right << " " << d;
  }
}

TEST(Compare, LeftAnteriorFlatteningGivesNegativeGrowingAs) {
  check_flattening("left_anterior", "right_anterior", &FlatnessScores::AS);
}

TEST(Compare, PosteriorFlatteningGivesPosteriorAsymmetry) {
  check_flattening("left_posterior", "right_posterior", &FlatnessScores::PAS);
}

TEST(Compare, IdenticalMeshesHaveNoChange) {
  HeadOptions o;
  const Mesh head = infant_head(o).mesh;
  const MeshFeatures f = compute_features(head);
  const Eigen::VectorXi same = Eigen::VectorXi::LinSpaced(head.V.rows(), 0, static_cast<int>(head.V.rows()) - 1);
  const CurvatureDifferences dc = curvature_differences(f, f, same);
  EXPECT_EQ(dc.H.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(dc.K.cwiseAbs().maxCoeff(), 0.0);
  const ChangedArea ds = changed_area(dc, f);
  ASSERT_EQ(ds.ds.size(), 3u);
  for (const auto& row : ds.ds)
    for (double v : row) EXPECT_EQ(v, 0.0);
}

TEST(Compare, ChangedAreaLiesInUnitInterval) {
  HeadOptions o;
  const Mesh a = infant_head(o).mesh;
  o.flatten_region = "left_anterior";
  o.flatten_depth_mm = 6;
  const Mesh b = infant_head(o).mesh;
  const MeshFeatures fa = compute_features(a), fb = compute_features(b);
  const Eigen::VectorXi same = Eigen::VectorXi::LinSpaced(a.V.rows(), 0, static_cast<int>(a.V.rows()) - 1);
  for (auto mode : {DifferenceDenominator::AbsSum, DifferenceDenominator::GuardedSum}) {
    CompareOptions co;
    co.dc_denominator = mode;
    const ChangedArea ds = changed_area(curvature_differences(fa, fb, same, co), fa, co);
    for (const auto& row : ds.ds)
      for (double v : row) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0);
      }
    EXPECT_GT(ds.ds[0][2], 0.0);          // the flattening changed some area
    EXPECT_GE(ds.ds[0][2], ds.ds[2][2]);  // higher thresholds select less
  }
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {

// An ellipsoid in the head frame: semi-axes a (x, width), b (y, up), c (z, length).
Mesh head_frame_ellipsoid(double a, double b, double c) {
  return ellipsoid(Eigen::Vector3d(a, b, c), 48).mesh;
}

TEST(Indices, EllipsoidCephalicIndexCircumferenceVolume) {
  for (const auto& [w, l] : {std::pair{56.0, 67.5}, {60.0, 60.0}, {50.0, 72.0}}) {
    const HeadIndices ix = head_indices(head_frame_ellipsoid(w, 60.0, l));
    EXPECT_NEAR(ix.cephalic_index, 100.0 * w / l, 0.5);
    EXPECT_NEAR(ix.plane_height_mm, 0.0, 1.01);  // widest section: the equator
    // Ramanujan's ellipse perimeter.
    const double h = std::pow(w - l, 2) / std::pow(w + l, 2);
    const double ramanujan = std::numbers::pi * (w + l) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
    EXPECT_NEAR(ix.head_circumference_mm, ramanujan, 0.005 * ramanujan);
    const double half_volume_ml = 2.0 / 3.0 * std::numbers::pi * w * 60.0 * l / 1000.0;
    EXPECT_NEAR(ix.volume_ml, half_volume_ml, 0.01 * half_volume_ml);
    EXPECT_LT(ix.cvai, 0.2);
  }
}

TEST(Indices, CvaiGrowsWithAsymmetry) {
  double prev = -1.0;
  for (double shear : {0.0, 0.05, 0.1, 0.15}) {
    HeadOptions o;
    o.vertices = 20000;
    o.asymmetry = shear;
    const Mesh head = transformed(infant_head(o).mesh, lps_to_head(Eigen::Vector3d::Zero()));
    const HeadIndices ix = head_indices(head);
    if (shear == 0.0) {
      EXPECT_NEAR(ix.cvai, 0.0, 0.2);
      EXPECT_NEAR(ix.cephalic_index, 100.0 * o.width_mm / o.length_mm, 0.5);
    }
    EXPECT_GT(ix.cvai, prev);
    prev = ix.cvai;
  }
  EXPECT_GT(prev, 3.0);
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {

TEST(Compare, ChangedAreaOfAKnownBump) {
  // A smooth bump (height 3 mm, cos^2 profile) over a geodesic disk of
  // radius 25 mm on a sphere of radius 60 mm: the changed area for H at
  // t = 0.25 matches the disk's share of the surface within 25 %.
  const double R = 60.0, rho = 25.0, h = 3.0;
  const AnalyticMesh s = icosphere(R, 40);
  Mesh b = s.mesh;
  for (Eigen::Index i = 0; i < b.V.rows(); ++i) {
    const Eigen::Vector3d u = b.V.row(i).normalized();
    const double d = R * std::acos(std::clamp(u.z(), -1.0, 1.0));
    if (d < rho) {
      const double w = std::cos(0.5 * std::numbers::pi * d / rho);
      b.V.row(i) += h * w * w * u.transpose();
    }
  }
  const MeshFeatures fa = compute_features(s.mesh), fb = compute_features(b);
  const Eigen::VectorXi same = Eigen::VectorXi::LinSpaced(b.V.rows(), 0, static_cast<int>(b.V.rows()) - 1);
  const ChangedArea ds = changed_area(curvature_differences(fa, fb, same), fa);
  const double share = 2 * std::numbers::pi * R * R * (1 - std::cos(rho / R)) / fa.total_area_mm2;
  EXPECT_NEAR(ds.ds[0][2], share, 0.25 * share);
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {

// --input-frame auto: a generated head under a random rotation of up to 180
// degrees is put back into LPS by the reference head.
TEST(AutoFrame, RecoversTheOrientationOfARotatedHead) {
  HeadOptions ref_options;
  const Mesh reference = infant_head(ref_options).clean;
  HeadOptions o;
  o.vertices = 12000;
  o.seed = 3;
  o.length_mm = 138.0;
  o.width_mm = 110.0;
  o.random_pose = true;
  o.pose_max_rotation_deg = 175.0;
  o.pose_max_translation_mm = 40.0;
  const HeadResult h = infant_head(o);
  const auto t0 = std::chrono::steady_clock::now();
  const FrameEstimate e = estimate_head_frame(h.mesh, reference);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // to_lps * pose should be a pure translation (the head's own frame is LPS).
  const Eigen::Matrix3d R = e.to_lps.R * h.pose.R;
  const double angle = std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  std::printf(
      "auto frame: orientation error %.2f deg, confidence %s, fit %.2f mm, symmetry %.2f mm (%.2f deg), %.2f s\n",
      angle, e.confidence.c_str(), e.fit_median_mm, e.symmetry_rms_mm, e.symmetry_correction_deg, seconds);
  EXPECT_LE(angle, 3.0);
  EXPECT_EQ(e.confidence, "high");
}

// Indices need a closed vault: a hole at the vertex is refused, an open base is not.
TEST(CompareBadInput, OpenVaultIsRefusedOpenBaseIsNot) {
  HeadOptions o;
  o.vertices = 8000;
  o.open_base = true;
  const Mesh open_base = infant_head(o).mesh;
  EXPECT_NO_THROW(head_indices(transformed(open_base, lps_to_head(open_base.V.colwise().mean()))));
  Mesh holed = open_base;
  Eigen::Index top = 0;
  holed.V.col(2).maxCoeff(&top);
  std::vector<Eigen::RowVector3i> keep;
  for (Eigen::Index f = 0; f < holed.F.rows(); ++f) {
    const Eigen::RowVector3d c =
        (holed.V.row(holed.F(f, 0)) + holed.V.row(holed.F(f, 1)) + holed.V.row(holed.F(f, 2))) / 3.0;
    if ((c - holed.V.row(top)).norm() > 12.0) keep.push_back(holed.F.row(f));
  }
  holed.F.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i) holed.F.row(static_cast<Eigen::Index>(i)) = keep[i];
  ScratchDir dir;
  write_mesh(holed, dir / "holed.ply");
  write_mesh(open_base, dir / "open.ply");
  const RunResult r = run_cranio("compare '" + (dir / "holed.ply").string() + "' '" + (dir / "open.ply").string() +
                                 "' -o '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("open above the measurement plane"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cranio::test
