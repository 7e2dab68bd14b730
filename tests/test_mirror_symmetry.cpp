// Flatness and asymmetry scores are exactly mirror
// symmetric in both presets. A surface and its mirror image (x -> -x in
// LPS, faces flipped) swap left and right, and AS / PAS negate, to 1e-9;
// a symmetric head scores |AS| <= 0.005 (normals on the midline and on
// band edges no longer fall to one side).
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <numbers>

#include "test_support.h"

namespace cranio::test {
namespace {

Mesh mirrored(Mesh m) {
  m.V.col(0) *= -1.0;
  m.F.col(1).swap(m.F.col(2));  // keep the faces outward
  return m;
}

// The preset's measure: the default's sector volumes, the thesis's 3.14.
FlatnessScores scores(const Mesh& lps, const CompareOptions& o) {
  const Mesh head = transformed(lps, lps_to_head(lps.V.colwise().mean()));
  if (o.flatness_measure == FlatnessMeasure::SectorVolume) return sector_scores(head, o.sectors, o.histogram);
  const MeshFeatures f = compute_features(head, o.features);
  return flatness_scores(f.vertex_normals, f.H, f.vertex_area, o.histogram, o.curvature);
}

struct Case {
  std::string name;
  Mesh mesh;
};

std::vector<Case> shapes() {
  std::vector<Case> out;
  HeadOptions o;
  o.vertices = 6000;
  out.push_back({"symmetric head", infant_head(o).clean});
  o.flatten_region = "left_anterior";
  o.flatten_depth_mm = 5.0;
  out.push_back({"left anterior flat head", infant_head(o).clean});
  o.flatten_region = "right_posterior";
  o.asymmetry = 0.08;
  out.push_back({"sheared right posterior flat head", infant_head(o).clean});
  Mesh e = ellipsoid({56.0, 70.0, 60.0}, 24).mesh;
  e.frame = Frame::Lps;
  out.push_back({"ellipsoid", e});
  if (has_shared_data()) {
    Mesh t = read_mesh(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp");
    out.push_back({"bundled infant template", t});
  }
  return out;
}

void expect_mirror_symmetric(const std::string& preset) {
  const Settings s = resolve_settings(preset, std::nullopt);
  for (const Case& c : shapes()) {
    const FlatnessScores a = scores(c.mesh, s.compare), b = scores(mirrored(c.mesh), s.compare);
    const double scale = std::max({a.LAFS, a.RAFS, a.LPFS, a.RPFS, 1.0});
    EXPECT_NEAR(a.LAFS, b.RAFS, 1e-9 * scale) << preset << ": " << c.name;
    EXPECT_NEAR(a.RAFS, b.LAFS, 1e-9 * scale) << preset << ": " << c.name;
    EXPECT_NEAR(a.LPFS, b.RPFS, 1e-9 * scale) << preset << ": " << c.name;
    EXPECT_NEAR(a.RPFS, b.LPFS, 1e-9 * scale) << preset << ": " << c.name;
    EXPECT_NEAR(a.AS, -b.AS, 1e-9) << preset << ": " << c.name;
    EXPECT_NEAR(a.PAS, -b.PAS, 1e-9) << preset << ": " << c.name;
    std::printf("%s, %s: AS %+.6f / mirrored %+.6f, PAS %+.6f / %+.6f\n", preset.c_str(), c.name.c_str(), a.AS, b.AS,
                a.PAS, b.PAS);
  }
}

// Without ../shared/data the generated shapes are tested and the test then
// reports Skipped for the infant template it could not test.
TEST(MirrorSymmetry, DefaultPresetSwapsSidesExactly) {
  expect_mirror_symmetric("default");
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data missing: the bundled infant template was not tested";
}
TEST(MirrorSymmetry, ThesisPresetSwapsSidesExactly) {
  expect_mirror_symmetric("thesis");
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data missing: the bundled infant template was not tested";
}

TEST(MirrorSymmetry, SymmetricHeadScoresSymmetric) {
  for (const char* preset : {"default", "thesis"}) {
    const Settings s = resolve_settings(preset, std::nullopt);
    HeadOptions o;
    o.vertices = 10000;
    const FlatnessScores f = scores(infant_head(o).clean, s.compare);
    EXPECT_LE(std::abs(f.AS), 0.005) << preset;
    EXPECT_LE(std::abs(f.PAS), 0.005) << preset;
  }
}

// The scores are read in the head frame, so a frame turned about the
// vertical axis (yaw) reads as asymmetry: on a symmetric head, AS and PAS
// move oppositely by about 0.005 per degree (docs/comparison.md, "Which
// frame the scores need").
TEST(MirrorSymmetry, FrameYawReadsAsSmallAsymmetry) {
  HeadOptions o;
  o.vertices = 20000;
  const Mesh head = infant_head(o).clean;
  const Settings s = resolve_settings("default", std::nullopt);
  double previous = 0.0, per_degree = 0.0;
  for (double deg : {0.5, 1.0, 2.0, 5.0}) {
    Similarity T;
    T.R = Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const FlatnessScores f = scores(transformed(head, T), s.compare);
    std::printf("yaw %.1f deg: AS %+.4f, PAS %+.4f\n", deg, f.AS, f.PAS);
    EXPECT_LT(f.AS * f.PAS, 0.0) << deg;  // front and back turn to opposite sides
    EXPECT_GT(std::abs(f.AS), previous) << deg;
    EXPECT_LE(std::abs(f.AS), 0.0065 * deg) << deg;
    EXPECT_LE(std::abs(f.PAS), 0.0065 * deg) << deg;
    // Linear in the angle: faces crossing the coronal plane hand their
    // volume between the front and back sectors continuously (a hard switch
    // there read 0.0060, 0.0050, 0.0056, 0.0054 per degree).
    if (per_degree == 0.0) per_degree = std::abs(f.AS) / deg;
    EXPECT_NEAR(std::abs(f.AS) / deg, per_degree, 0.05 * per_degree) << deg;
    previous = std::abs(f.AS);
  }
}

TEST(MirrorSymmetry, MidlineNormalsSplitBetweenTheSides) {
  // Normals exactly on the mid-sagittal plane (head-frame x = 0) sit on the
  // edge between the left and right bands: half their weight goes to each.
  CompareOptions o;
  MatrixX3d n(2, 3);
  n << 0.0, 0.5, std::sqrt(0.75), 0.0, -0.5, std::sqrt(0.75);  // anterior, one up, one down (head frame)
  const Eigen::VectorXd H = Eigen::VectorXd::Constant(2, 0.02), area = Eigen::VectorXd::Ones(2);
  const FlatnessScores f = flatness_scores(n, H, area, o.histogram, o.curvature);
  EXPECT_DOUBLE_EQ(f.histogram.weight.sum(),
                   2.0 * normalised_curvature(0.02, o.curvature.alpha_principal, NegativeCurvature::Clamp));
  EXPECT_EQ(f.AS, 0.0);
  EXPECT_GT(f.LAFS, 0.0);
  EXPECT_DOUBLE_EQ(f.LAFS, f.RAFS);
}

TEST(MirrorSymmetry, EquatorNormalsLandAlikeWhateverTheSignOfTheRounding) {
  // A normal on the head's equator (elevation 0, the posterior band's upper
  // edge) comes out a few ulp above or below it depending on the arithmetic
  // (the mirror image's normal, another compiler's contraction). Both give
  // half their weight to the band; before, one counted whole and one not.
  CompareOptions o;
  const Eigen::VectorXd H = Eigen::VectorXd::Constant(1, 0.02), area = Eigen::VectorXd::Ones(1);
  const double w = normalised_curvature(0.02, o.curvature.alpha_principal, NegativeCurvature::Clamp);
  std::vector<double> lpfs;
  for (double y : {1e-17, 0.0, -1e-17}) {
    MatrixX3d n(1, 3);
    n << -std::sqrt(0.5), y, -std::sqrt(0.5);  // posterior, 45 degrees to one side (head frame)
    const FlatnessScores f = flatness_scores(n, H, area, o.histogram, o.curvature);
    EXPECT_DOUBLE_EQ(f.histogram.weight.sum(), w) << y;
    EXPECT_EQ(f.RPFS, 0.0) << y;
    lpfs.push_back(f.LPFS);
  }
  EXPECT_DOUBLE_EQ(lpfs[0], 0.5 * w);
  EXPECT_EQ(lpfs[0], lpfs[1]);
  EXPECT_EQ(lpfs[1], lpfs[2]);
}

TEST(MirrorSymmetry, OddAzimuthBinsAreRefused) {
  CompareOptions o;
  o.histogram.azimuth_bins = 11;
  MatrixX3d n(1, 3);
  n << 0, 0, 1;
  EXPECT_THROW(flatness_scores(n, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Ones(1), o.histogram), InputError);
}

}  // namespace
}  // namespace cranio::test
