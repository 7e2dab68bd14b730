// The default preset's flatness measure (sector volumes)
// has the right sign and grows with depth for every flattening profile:
// planar cuts and gentle indentations, 1-8 mm deep, 20-60 mm across,
// centred anywhere in the anterior and posterior quadrants of either side,
// on the head generator, an ellipsoid and the bundled infant template. It
// agrees between 10k and 100k vertices and survives a similarity move.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <cmath>
#include <numbers>

#include "test_support.h"

namespace cranio::test {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A direction in LPS (+x left, +y posterior, +z superior): `side` +1 left,
// -1 right; `front` +1 anterior, -1 posterior; `from_midline_deg` from the
// anterior (or posterior) midline towards the side; `up_deg` above the
// horizontal.
Eigen::Vector3d direction(int side, int front, double from_midline_deg, double up_deg) {
  const double a = from_midline_deg * kDeg, e = up_deg * kDeg;
  return Eigen::Vector3d(side * std::sin(a) * std::cos(e), -front * std::cos(a) * std::cos(e), std::sin(e));
}

// Everything beyond the plane `depth_mm` inside the outermost point along d
// is projected onto the plane: a planar flattening.
Mesh planar_cut(Mesh m, const Eigen::Vector3d& d, double depth_mm) {
  const Eigen::Vector3d c = area_centroid(m);
  const Eigen::VectorXd proj = (m.V.rowwise() - c.transpose()) * d;
  const double plane = proj.maxCoeff() - depth_mm;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    if (proj(v) > plane) m.V.row(v) -= (proj(v) - plane) * d.transpose();
  return m;
}

// A gentle flattening of the given width (mm across) at the head's radius.
Mesh gentle(Mesh m, const Eigen::Vector3d& d, double depth_mm, double width_mm) {
  const Eigen::Vector3d c = area_centroid(m);
  const double radius = ((m.V.rowwise() - c.transpose()) * d).maxCoeff();
  flatten_patch(m, c, d, 0.5 * width_mm / radius / kDeg, depth_mm);
  return m;
}

FlatnessScores sectors(const Mesh& lps, const CompareOptions& o = {}) {
  return sector_scores(transformed(lps, lps_to_head(lps.V.colwise().mean())), o.sectors, o.histogram);
}

// Formula 3.13/3.14 as the thesis preset computes it, on an LPS surface.
FlatnessScores thesis_scores(const Mesh& lps, const Settings& s) {
  const Mesh head = transformed(lps, lps_to_head(lps.V.colwise().mean()));
  const MeshFeatures f = compute_features(head, s.compare.features);
  return flatness_scores(f.vertex_normals, f.H, f.vertex_area, s.compare.histogram, s.compare.curvature);
}

std::vector<std::pair<std::string, Mesh>> shapes() {
  std::vector<std::pair<std::string, Mesh>> out;
  HeadOptions o;
  o.vertices = 20000;
  out.emplace_back("head generator", infant_head(o).clean);
  Mesh e = ellipsoid({56.0, 70.0, 60.0}, 40).mesh;
  out.emplace_back("ellipsoid", e);
  if (has_shared_data()) {
    // The template is not in LPS (its glabella is at +y): it is put into
    // its anatomical frame by its own landmark file (tragia, glabella,
    // opisthocranion), so that "left of the midline" means the anatomical
    // mid-sagittal plane, not its file's axes, which are turned a few
    // degrees from it.
    const auto dir = shared_data() / "infant-template";
    const Mesh raw = read_mesh(dir / "CutExternalHeadSurface.vtp");
    const LandmarkFrame f = landmark_head_frame(read_landmarks(dir / "landmarks_3dphoto_registration.vtp"), &raw);
    out.emplace_back("infant template", transformed(raw, f.to_lps));
  }
  return out;
}

TEST(FlatnessProfiles, SignIsRightAndGrowsWithDepthForEveryProfile) {
  const std::vector<double> depths{1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
  int cases = 0;
  double weakest = 1e9;
  auto all = shapes();
  all.emplace_back("long ellipsoid", ellipsoid({50.0, 78.0, 58.0}, 40).mesh);  // 100 x 156 x 116 mm
  for (const auto& [name, base] : all) {
    const FlatnessScores b0 = sectors(base);
    for (int side : {+1, -1})
      for (int front : {+1, -1})
        for (double up : front > 0 ? std::vector<double>{20.0, 30.0, 40.0} : std::vector<double>{5.0, 15.0, 25.0})
          for (double from_midline : {10.0, 20.0, 45.0, 70.0, 80.0})
            for (int profile = 0; profile < 4; ++profile) {  // planar, gentle 20 / 40 / 60 mm
              const Eigen::Vector3d d = direction(side, front, from_midline, up);
              double previous = 0.0;
              for (double depth : depths) {
                const double width = profile == 1 ? 20.0 : profile == 2 ? 40.0 : 60.0;
                const Mesh m = profile == 0 ? planar_cut(base, d, depth) : gentle(base, d, depth, width);
                const FlatnessScores s = sectors(m);
                // The flattened side loses volume: AS (PAS) moves to the side's sign.
                const double change = front > 0 ? s.AS - b0.AS : s.PAS - b0.PAS;
                const std::string what =
                    name + (side > 0 ? " left " : " right ") + (front > 0 ? "anterior" : "posterior") + " at " +
                    std::to_string(static_cast<int>(from_midline)) + " deg, " + std::to_string(static_cast<int>(up)) +
                    " deg up, profile " + std::to_string(profile) + ", depth " + std::to_string(depth);
                EXPECT_LT(side * change, 0.0) << what;
                EXPECT_GT(std::abs(change), previous) << what;
                previous = std::abs(change);
                weakest = std::min(weakest, std::abs(change));
                ++cases;
              }
            }
  }
  std::printf("sector-volume flattening matrix: %d cases asserted, smallest |dAS| %.5f\n", cases, weakest);
  if (!has_shared_data())
    GTEST_SKIP() << "../shared/data missing: the generated shapes passed, the infant template was not tested";
}

// The thesis's formula 3.14 (the thesis preset) on the same profiles: the
// table in docs/comparison.md. A gentle flattening concentrates normals and
// reads as expected; a planar cut makes c(H) ~ 0 on the patch and flips the
// sign. This characterises the literal formula; it is not the default.
TEST(FlatnessProfiles, ThesisMeasureFlipsWithThePlanarProfile) {
  const Settings s = resolve_settings("thesis", std::nullopt);
  HeadOptions o;
  o.vertices = 20000;
  const Mesh base = infant_head(o).clean;
  auto thesis_as = [&](const Mesh& m) { return thesis_scores(m, s).AS; };
  const double a0 = thesis_as(base);
  const Eigen::Vector3d d = direction(+1, +1, 45.0, 30.0);
  int planar_wrong = 0, gentle_wrong = 0;
  const double s0 = sectors(base).AS;
  std::printf(
      "left anterior at 45 deg, change of AS: depth, thesis 3.14 planar, gentle 40 mm; sector volumes planar, gentle "
      "40 mm (expected < 0)\n");
  for (double depth : {1.0, 2.0, 4.0, 8.0}) {
    const Mesh planar = planar_cut(base, d, depth), soft = gentle(base, d, depth, 40.0);
    const double p = thesis_as(planar) - a0, g = thesis_as(soft) - a0;
    std::printf("  %.0f mm: %+.4f %+.4f; %+.4f %+.4f\n", depth, p, g, sectors(planar).AS - s0, sectors(soft).AS - s0);
    planar_wrong += p >= 0.0;
    gentle_wrong += g >= 0.0;
  }
  EXPECT_EQ(gentle_wrong, 0);
  EXPECT_GT(planar_wrong, 0);  // the flip the default measure removes
}

// The thesis's 3.14 over the matrix (head generator, 10k vertices): which
// profiles flip its sign or fail to grow, for the table in
// docs/comparison.md. Characterisation: only the known planar flip is
// asserted.
TEST(FlatnessProfiles, ThesisMeasureMatrix) {
  const Settings s = resolve_settings("thesis", std::nullopt);
  HeadOptions o;
  o.vertices = 10000;
  const Mesh base = infant_head(o).clean;
  auto thesis = [&](const Mesh& m) { return thesis_scores(m, s); };
  const FlatnessScores b0 = thesis(base);
  const char* names[4] = {"planar cut", "gentle 20 mm", "gentle 40 mm", "gentle 60 mm"};
  int planar_wrong = 0;
  std::printf("thesis 3.14 matrix (12 places x 4 depths per profile): wrong sign, not growing\n");
  for (int profile = 0; profile < 4; ++profile) {
    int wrong = 0, flat = 0, cases = 0;
    for (int side : {+1, -1})
      for (int front : {+1, -1})
        for (double from_midline : {20.0, 45.0, 70.0}) {
          const Eigen::Vector3d d = direction(side, front, from_midline, front > 0 ? 30.0 : 15.0);
          double previous = 0.0;
          for (double depth : {1.0, 2.0, 4.0, 8.0}) {
            const double width = profile == 1 ? 20.0 : profile == 2 ? 40.0 : 60.0;
            const FlatnessScores t = thesis(profile == 0 ? planar_cut(base, d, depth) : gentle(base, d, depth, width));
            const double change = front > 0 ? t.AS - b0.AS : t.PAS - b0.PAS;
            wrong += side * change >= 0.0;
            flat += std::abs(change) <= previous;
            previous = std::abs(change);
            ++cases;
          }
        }
    std::printf("  %-13s %2d of %d, %2d of %d\n", names[profile], wrong, cases, flat, cases);
    if (profile == 0) planar_wrong = wrong;
  }
  EXPECT_GT(planar_wrong, 0);  // the flip the default measure removes
}

TEST(FlatnessProfiles, AMidlinePatchOnTheTemplateGrowsInProportionToDepth) {
  // The case that once did not grow: a 60 mm gentle patch centred 10
  // degrees right of the midline on the template reaches 15 degrees over
  // it, so its asymmetry is the small difference of the two sides' losses.
  // The centre moves with the flattening (0.006 mm sideways per mm); the
  // change of AS stays proportional to the depth (it read 0.00078 at 1 mm
  // and 0.00064 at 2 mm while faces on the coronal plane switched bands).
  if (!has_shared_data()) GTEST_SKIP() << "SKIPPED: ../shared/data missing, the infant template is not tested";
  const Mesh base = shapes().back().second;
  const Eigen::Vector3d d = direction(-1, +1, 10.0, 30.0);
  const double a0 = sectors(base).AS;
  const double per_mm = (sectors(gentle(base, d, 1.0, 60.0)).AS - a0) / 1.0;
  EXPECT_GT(per_mm, 0.0);  // the right side is flatter
  for (double depth : {0.25, 0.5, 1.5, 2.0, 3.0, 4.0, 8.0}) {
    const double per = (sectors(gentle(base, d, depth, 60.0)).AS - a0) / depth;
    std::printf("template, right anterior 10 deg, gentle 60 mm, %.2f mm: dAS/mm %.6f\n", depth, per);
    EXPECT_NEAR(per, per_mm, 0.1 * per_mm) << depth;
  }
}

TEST(FlatnessProfiles, AnOpenScanReadsAsTheClosedHeadDoes) {
  // A 3dMD capture has no base, and how much of the lower head it holds
  // varies. The sectors are seen from the fitted sphere's centre, which the
  // missing base does not move as it moves the area centroid (with the
  // centroid the posterior reading fell from 0.021 to 0.0013 when the head
  // was cut 10 mm below its centroid).
  HeadOptions o;
  o.vertices = 20000;
  const Mesh closed = infant_head(o).clean;
  const Eigen::Vector3d c = area_centroid(closed);
  for (int side : {+1, -1})
    for (int front : {+1, -1}) {
      const Eigen::Vector3d d = direction(side, front, 45.0, front > 0 ? 30.0 : 15.0);
      auto change = [&](const Mesh& m) {
        const FlatnessScores s = sectors(planar_cut(m, d, 4.0)), s0 = sectors(m);
        return front > 0 ? s.AS - s0.AS : s.PAS - s0.PAS;
      };
      const double whole = change(closed);
      EXPECT_LT(side * whole, 0.0);
      for (double below : {10.0, 20.0, 30.0}) {
        const Mesh open = crop_by_plane(closed, c - below * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ());
        ASSERT_LT(open.F.rows(), closed.F.rows());
        const double cut = change(open);
        std::printf("4 mm planar cut, side %+d, front %+d: closed %+.5f, open %.0f mm below the centroid %+.5f\n", side,
                    front, whole, below, cut);
        EXPECT_NEAR(cut, whole, 0.15 * std::abs(whole)) << below;
      }
    }
}

TEST(FlatnessProfiles, ScoresDoNotDependOnWhereTheHeadLies) {
  // The head frame's origin need not be near the head (a landmark frame, a
  // scanner's frame): the centre is found from the surface alone.
  HeadOptions o;
  o.vertices = 8000;
  const Mesh m = gentle(infant_head(o).clean, direction(-1, -1, 45.0, 15.0), 4.0, 40.0);
  const Mesh head = transformed(m, lps_to_head(m.V.colwise().mean()));
  Similarity far;
  far.t = Eigen::Vector3d(240.0, -180.0, 310.0);
  const FlatnessScores a = sector_scores(head), b = sector_scores(transformed(head, far));
  EXPECT_GT(a.PAS, 0.0);  // right posterior flatter
  EXPECT_NEAR(b.PAS, a.PAS, 1e-9);
  EXPECT_NEAR(b.AS, a.AS, 1e-9);
  EXPECT_NEAR(b.RPFS, a.RPFS, 1e-9);
}

TEST(FlatnessProfiles, AFlatPatchHasNoCentreToSeeAHeadFrom) {
  Mesh disk = ellipsoid({60.0, 60.0, 60.0}, 40).mesh;
  disk.V.col(2).setConstant(0.0);  // squashed flat: no sphere fits
  EXPECT_THROW(sector_scores(disk), InputError);
  SectorOptions o;
  o.posterior_min_deg = o.posterior_max_deg;  // an empty band is a configuration error
  EXPECT_THROW(sector_scores(ellipsoid({56.0, 70.0, 60.0}, 20).mesh, o), InputError);
}

TEST(FlatnessProfiles, SymmetricShapesScoreSymmetric) {
  HeadOptions o;
  o.vertices = 20000;
  for (const Mesh& m : {infant_head(o).clean, ellipsoid({56.0, 70.0, 60.0}, 40).mesh}) {
    const FlatnessScores s = sectors(m);
    std::printf("symmetric shape: AS %+.5f, PAS %+.5f\n", s.AS, s.PAS);
    EXPECT_LE(std::abs(s.AS), 0.005);
    EXPECT_LE(std::abs(s.PAS), 0.005);
    EXPECT_GT(s.LAFS, 0.01);  // a share of the volume, density-independent
    EXPECT_LT(s.LAFS, 0.5);
  }
}

TEST(FlatnessProfiles, AgreesBetween10kAnd100kVertices) {
  for (int profile = 0; profile < 2; ++profile) {
    double as[2], lafs[2];
    for (int k = 0; k < 2; ++k) {
      HeadOptions o;
      o.vertices = k == 0 ? 10000 : 100000;
      const Mesh base = infant_head(o).clean;
      const Eigen::Vector3d d = direction(+1, +1, 45.0, 30.0);
      const Mesh m = profile == 0 ? planar_cut(base, d, 4.0) : gentle(base, d, 4.0, 40.0);
      const FlatnessScores s = sectors(m);
      as[k] = s.AS;
      lafs[k] = s.LAFS;
    }
    EXPECT_NEAR(as[0], as[1], 0.1 * std::abs(as[1])) << "profile " << profile;
    EXPECT_NEAR(lafs[0], lafs[1], 0.1 * lafs[1]) << "profile " << profile;
    std::printf("profile %d: AS %.5f at 10k, %.5f at 100k; LAFS %.5f / %.5f\n", profile, as[0], as[1], lafs[0],
                lafs[1]);
  }
}

TEST(FlatnessProfiles, ComparisonScoresSurviveASimilarityMove) {
  // The comparison registers b onto a: a moved, rotated, scaled copy of the
  // flattened head scores as the flattened head does.
  HeadOptions o;
  o.vertices = 8000;
  const Mesh a = infant_head(o).clean;
  const Mesh flat = gentle(a, direction(-1, -1, 45.0, 15.0), 5.0, 50.0);
  const Similarity T = random_similarity({25.0, 20.0, 0.9, 1.1}, 11);
  const Settings s = resolve_settings("default", std::nullopt);
  const Comparison c = compare_surfaces(a, transformed(flat, T), s.compare);
  const FlatnessScores direct = sectors(flat);
  EXPECT_GT(c.b_scores.PAS, 0.0);  // right posterior flatter
  EXPECT_NEAR(c.b_scores.PAS, direct.PAS, 0.1 * std::abs(direct.PAS));
  EXPECT_NEAR(c.b_scores.RPFS, direct.RPFS, 0.1 * direct.RPFS);
}

}  // namespace
}  // namespace cranio::test
