// The comparison framework's formulas and scores against known answers.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>

#include <cranio/compare.h>
#include <cranio/io.h>
#include <cranio/synth.h>

#include <numbers>

#include "registration_cases.h"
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

// b is a's head with a 6 mm flattening, sampled differently and posed at
// random: the registration's truth is the inverse of that pose. CPD alone
// lets the flattening pull the pose by about a degree; the refinement's
// biweight gives the flattened points no pull.
TEST(Compare, AFlatteningDoesNotPullThePose) {
  HeadOptions o;
  o.vertices = 20000;
  const Mesh a = infant_head(o).mesh;
  o.vertices = 22000;
  o.flatten_region = "left_anterior";
  o.flatten_depth_mm = 6.0;
  o.seed = 3;
  o.random_pose = true;
  o.pose_max_rotation_deg = 30.0;
  const HeadResult b = infant_head(o);
  const Similarity truth = b.pose.inverse();
  const auto error_deg = [&](const Comparison& c) { return rotation_error_deg(c.registration.similarity.R, truth.R); };
  const Comparison refined = compare_surfaces(a, b.mesh);
  CompareOptions cpd_only;
  cpd_only.refine.max_iterations = 0;
  cpd_only.registration.linear_points = 0;
  const Comparison plain = compare_surfaces(a, b.mesh, cpd_only);
  CompareOptions huber_only;
  huber_only.refine.tukey_c = 0.0;
  const Comparison huber = compare_surfaces(a, b.mesh, huber_only);
  std::printf("pose error, degrees: CPD alone %.4f, Huber refinement %.4f, then biweight %.5f\n", error_deg(plain),
              error_deg(huber), error_deg(refined));
  EXPECT_GT(error_deg(plain), 1.0);     // docs/comparison.md: 1.55
  EXPECT_GT(error_deg(huber), 0.3);     // 0.53
  EXPECT_LT(error_deg(refined), 0.01);  // 0.007
  // The moved points and the correspondence are the refined ones.
  const Eigen::VectorXd err = (refined.registration.moved - truth.apply(b.mesh.V)).rowwise().norm();
  EXPECT_LT(std::sqrt(err.squaredNorm() / static_cast<double>(err.size())), 0.03);
  ASSERT_EQ(refined.registration.correspondence.size(), a.V.rows());
  for (Eigen::Index n = 0; n < a.V.rows(); n += 97) {
    const Eigen::Index m = refined.registration.correspondence(n);
    EXPECT_NEAR((refined.registration.moved.row(m) - a.V.row(n)).norm(), refined.registration.match_distance(n), 1e-12);
  }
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
    CurvatureOptions co;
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

// --input-frame auto with only the generated faceless head as reference:
// on the bundled infant template (RAS, turned into LPS), a real vault cut
// at the brow, the vault alone cannot be told front from back by the
// generated shape (about 20 degrees off). What must hold
// is that it never claims high confidence when it is wrong, so that compare
// stops with exit 3. The default references include the template itself
// (test_auto_frame.cpp).
TEST(AutoFrame, NeverClaimsHighConfidenceWhenWrongOnTheInfantTemplate) {
  if (!has_shared_data()) GTEST_SKIP() << "SKIPPED: ../shared/data missing, the template is not tested";
  Mesh t = read_mesh(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp");
  t.V.col(0) *= -1.0;
  t.V.col(1) *= -1.0;
  const FrameEstimate e = estimate_head_frame(t, infant_head(HeadOptions{}).clean);
  const double err = std::acos(std::clamp((e.to_lps.R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  std::printf("template in LPS: auto frame %.2f deg from LPS, confidence %s, fit median %.2f mm\n", err,
              e.confidence.c_str(), e.fit_median_mm);
  if (err > 5.0) {
    EXPECT_EQ(e.confidence, "low");
  }
}

// --input-frame auto: a generated faceless head under a random rotation of
// up to 180 degrees is put back into LPS by the same generator's head. Its
// reversed pose fits almost as well (only the egg shape tells front from
// back), so the confidence is not high; heads with a face are in
// test_auto_frame.cpp.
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
      "auto frame: orientation error %.2f deg, confidence %s (margin %.3f), fit %.2f mm, symmetry %.2f mm "
      "(%.2f deg), %.2f s\n",
      angle, e.confidence.c_str(), e.margin, e.fit_median_mm, e.symmetry_rms_mm, e.symmetry_correction_deg, seconds);
  EXPECT_LE(angle, 0.5);  // docs/comparison.md: within 0.43 deg
  EXPECT_NE(e.confidence, "high");
}

// Open and partial surfaces: small holes are filled
// before the indices, a vault open beyond that loses only its volume, and a
// partial scan keeps its maps and DS while its indices are unavailable.
Mesh without_faces_near(const Mesh& m, const Eigen::RowVector3d& p, double radius_mm) {
  std::vector<Eigen::RowVector3i> keep;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0;
    if ((c - p).norm() > radius_mm) keep.push_back(m.F.row(f));
  }
  Mesh out = m;
  out.F.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i) out.F.row(static_cast<Eigen::Index>(i)) = keep[i];
  return out;
}

TEST(OpenSurfaces, SmallHolesAreFilledLargeOnesCostTheVolume) {
  HeadOptions o;
  o.vertices = 8000;
  o.open_base = true;
  const Mesh open_base = infant_head(o).mesh;
  const Similarity to_head = lps_to_head(open_base.V.colwise().mean());
  const HeadIndices whole = head_indices(transformed(open_base, to_head));
  EXPECT_TRUE(whole.unavailable.empty());
  EXPECT_EQ(whole.holes_filled, 0);
  Eigen::Index top = 0;
  open_base.V.col(2).maxCoeff(&top);
  // A hole of 9 mm radius at the vertex (its zig-zag rim about 85 mm
  // round on this 2.7 mm mesh): filled, the volume within 0.5 %.
  const Mesh holed = without_faces_near(open_base, open_base.V.row(top), 9.0);
  const HeadIndices small = head_indices(transformed(holed, to_head));
  EXPECT_EQ(small.holes_filled, 1);
  EXPECT_NEAR(small.filled_area_mm2, std::numbers::pi * 81.0, 0.35 * std::numbers::pi * 81.0);
  EXPECT_TRUE(small.unavailable.empty());
  EXPECT_NEAR(small.volume_ml / whole.volume_ml, 1.0, 0.005);
  EXPECT_NEAR(small.cephalic_index, whole.cephalic_index, 0.05);
  // A 35 mm hole (about 220 mm round): left open, the volume unavailable,
  // the other indices kept.
  const HeadIndices large =
      head_indices(transformed(without_faces_near(open_base, open_base.V.row(top), 35.0), to_head));
  EXPECT_EQ(large.holes_filled, 0);
  EXPECT_TRUE(std::isnan(large.volume_ml));
  ASSERT_TRUE(large.unavailable.contains("volume_ml"));
  EXPECT_NE(large.unavailable.at("volume_ml").find("open above the measurement plane"), std::string::npos);
  EXPECT_NEAR(large.cephalic_index, whole.cephalic_index, 0.05);
  EXPECT_NEAR(large.head_circumference_mm, whole.head_circumference_mm, 0.5);
}

TEST(OpenSurfaces, APartialScanKeepsItsMapsAndNamesWhatItLacks) {
  HeadOptions o;
  o.vertices = 8000;
  const Mesh head = infant_head(o).clean;  // LPS
  // The face and front of the head only: everything behind the ears cut.
  const Mesh front = crop_by_plane(head, head.V.colwise().mean().transpose(), {0, -1, 0});
  ScratchDir dir;
  write_mesh(front, dir / "front.ply");
  write_mesh(head, dir / "head.ply");
  const RunResult r = run_cranio("compare '" + (dir / "front.ply").string() + "' '" + (dir / "head.ply").string() +
                                 "' -o '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("a    cephalic_index unavailable: no closed axial cross-section"), std::string::npos) << r.out;
  const auto m = nlohmann::json::parse(read_file(dir / "out" / "metrics.json"));
  EXPECT_TRUE(m["a"]["indices"]["cephalic_index"].is_null());
  EXPECT_TRUE(m["a"]["indices"]["volume_ml"].is_null());
  EXPECT_TRUE(m["a"]["LAFS"].is_null());
  EXPECT_TRUE(m["a"]["indices"]["unavailable"].contains("flatness"));
  EXPECT_TRUE(m["a"]["thesis_3_14"]["LAFS"].is_number());
  EXPECT_TRUE(m["b"]["indices"]["cephalic_index"].is_number());
  EXPECT_TRUE(m["DS"]["0.5"]["mean"].is_number());
  EXPECT_FALSE(m["a"]["indices"]["cephalic_index_reference"]["placed"].get<bool>());
  EXPECT_NE(read_file(dir / "out" / "report.html").find("cephalic_index of a unavailable"), std::string::npos);
}

}  // namespace
}  // namespace cranio::test
