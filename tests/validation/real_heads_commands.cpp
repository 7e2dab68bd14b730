// Validation on real people's scans (label "validation"): the commands that
// take a surface, run on posed copies of one real head. Truth needs none:
// a rigid copy is the same head, so an atlas of copies has no spread and a
// comparison of a copy with its original finds no change (docs/comparison.md,
// "Calibration on real scans").
#include <gtest/gtest.h>

#include <cranio/atlas.h>
#include <cranio/io/mesh_io.h>
#include <cranio/pipeline.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "../test_support.h"
#include "real_scans.h"

namespace cranio::test {
namespace {

constexpr int kPoses = 5;         // atlas members: the scan as it comes, then four random poses of any rotation
constexpr int kComparePoses = 4;  // comparisons: the scan as it comes against three random poses

Run default_run() {
  Run run;
  run.settings = resolve_settings("default", std::nullopt);
  return run;
}

// Writes the scan in pose k (0: as it comes) and returns the file.
std::filesystem::path posed_copy(const Mesh& scan, int k, const ScratchDir& dir, const std::string& name) {
  const Eigen::Vector3d centre = scan.V.colwise().mean().transpose();
  const Similarity T =
      k == 0 ? Similarity{} : random_pose(700 + 13 * static_cast<std::uint32_t>(k), 180.0, 30.0, centre);
  const std::filesystem::path file = dir / (name + "_pose" + std::to_string(k) + ".ply");
  write_mesh(transformed(scan, T), file);
  return file;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// An atlas bin built from kPoses posed copies of one head, each placed by
// --input-frame auto: every copy is merged, and the bin's spread is that of
// one head: under 0.5 mm at all but a few vertices.
void expect_no_spread(const std::string& name, const Mesh& scan) {
  ScratchDir dir;
  const Run run = default_run();
  const std::string store = (dir / "store").string();
  (void)run_atlas_init(store, false, run);
  for (int k = 0; k < kPoses; ++k) {
    AtlasAddRequest rq;
    rq.store = store;
    rq.input = posed_copy(scan, k, dir, name).string();
    rq.age_months = 6.0;
    rq.sex = "F";
    rq.subject = "copy" + std::to_string(k);
    rq.frame.frame = "auto";
    const AtlasAddRun r = run_atlas_add(rq, run);
    std::printf("%s pose %d: frame %s, member %d, rms %.3f mm\n", name.c_str(), k, r.frame.confidence.c_str(),
                r.result.members, r.result.measures.registration_rms);
  }
  const Atlas atlas = load_atlas(store, bin_for(6.0, "F", run.settings.atlas).name());
  ASSERT_EQ(atlas.members, kPoses) << name;
  const Eigen::VectorXd sd = atlas.std_mm();
  std::vector<double> v;
  for (Eigen::Index i = 0; i < sd.size(); ++i)
    if (std::isfinite(sd[i])) v.push_back(sd[i]);
  const double p50 = quantile(v, 0.5), p95 = quantile(v, 0.95), p99 = quantile(v, 0.99), top = quantile(v, 1.0);
  const auto over = std::count_if(v.begin(), v.end(), [](double x) { return x >= 0.5; });
  std::printf(
      "atlas of posed copies | %s | %d members | spread median %.3f, p95 %.3f, p99 %.3f, max %.3f mm | %td of %zu "
      "vertices at 0.5 mm or more |\n",
      name.c_str(), atlas.members, p50, p95, p99, top, over, v.size());
  // Measured on the MRI head: p95 0.17 mm, p99 0.26 mm, 4 vertices of
  // 12,633 at 0.5 mm or more, the largest 0.67 mm (the target is 0.5 mm).
  EXPECT_LT(p95, 0.25) << name;
  EXPECT_LT(p99, 0.5) << name;
  EXPECT_LE(static_cast<std::size_t>(over), v.size() / 1000) << name;
}

// A comparison of each posed copy (b) with the scan as it comes (a), both
// placed by --input-frame auto: the same head, so no change. A copy whose
// frame is of low confidence is refused (exit 3), as it should be; the
// count of those is printed and bounded by the frame's calibration.
// Measured: the MRI head and headsq unchanged in every pose (DS at most
// 0.0002), Colin27 in 1 of 3 (2 low), the composite face in 3 of 3, the
// laser face refused in all (its frame is low throughout).
void expect_unchanged(const std::string& name, const Mesh& scan, int max_refused) {
  ScratchDir dir;
  Run run = default_run();
  run.settings.report.render.enabled = false;  // the numbers are measured here, not the pictures
  const std::string a = posed_copy(scan, 0, dir, name).string();
  int refused = 0;
  for (int k = 1; k < kComparePoses; ++k) {
    CompareRequest rq;
    rq.a = a;
    rq.b = posed_copy(scan, k, dir, name).string();
    rq.frame.frame = "auto";
    rq.out_dir = dir / ("out" + std::to_string(k));
    CompareRun r;
    try {
      r = run_compare(rq, run);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("confidence"), std::string::npos)
          << name << " pose " << k << ": " << e.what();
      std::printf("%s pose %d: refused: %s\n", name.c_str(), k, e.what());
      ++refused;
      continue;
    }
    const Comparison& c = r.comparison;
    std::printf(
        "compare posed copy | %s | pose %d | rms %.3f mm | DS(%.2f) H %.4f K %.4f | AS %.4f / %.4f | CI %.2f / %.2f "
        "|\n",
        name.c_str(), k, c.registration.rms, c.changed.thresholds[0], c.changed.ds[0][2], c.changed.ds[0][3],
        c.a_scores.AS, c.b_scores.AS, c.a_indices.cephalic_index, c.b_indices.cephalic_index);
    EXPECT_TRUE(c.quality.passed) << name << " pose " << k << ": " << c.quality.failures;
    // Measured on the real heads: DS(0.25) at most 0.0002, scores and
    // indices equal to four decimals.
    EXPECT_LT(c.changed.ds[0][2], 0.001) << name << " pose " << k;
    EXPECT_LT(c.changed.ds[0][3], 0.001) << name << " pose " << k;
    const auto same = [](double x, double y, double tol) {
      return std::isnan(x) ? std::isnan(y) : std::abs(x - y) <= tol;
    };
    EXPECT_TRUE(same(c.a_scores.AS, c.b_scores.AS, 1e-3)) << name << " pose " << k;
    EXPECT_TRUE(same(c.a_scores.PAS, c.b_scores.PAS, 1e-3)) << name << " pose " << k;
    EXPECT_TRUE(same(c.a_indices.cephalic_index, c.b_indices.cephalic_index, 0.05)) << name << " pose " << k;
  }
  EXPECT_LE(refused, max_refused) << name;
}

// Twice the signed volume the faces enclose round the centroid over its
// magnitude: 1 for an outward star-shaped surface, -1 inward.
double outward_share(const Mesh& m) {
  const Eigen::RowVector3d c = m.V.colwise().mean();
  double s = 0.0, a = 0.0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const double v = (m.V.row(m.F(f, 0)) - c).dot((m.V.row(m.F(f, 1)) - c).cross(m.V.row(m.F(f, 2)) - c));
    s += v;
    a += std::abs(v);
  }
  return a > 0.0 ? s / a : 0.0;
}

}  // namespace

// `cranio surface` of every real volume faces outward: a T1 MRI cut at
// the shoulders by its field of view came out inward, and its comparison
// then failed ("the surface encloses no volume").
TEST(RealHeadSurface, SkinSurfacesFaceOutward) {
  REQUIRE_SHARED_DATA();
  for (const auto& [name, mesh] : {std::pair<const char*, const Mesh*>{"mri_head", &mri_skin()},
                                   {"headsq", &headsq_skin()},
                                   {"colin27", &colin27_skin()},
                                   {"coarse_mri", &headmr_skin()}}) {
    const double share = outward_share(*mesh);
    std::printf("%s: outward share %.3f\n", name, share);
    EXPECT_GT(share, 0.5) << name;
  }
}

// The real T1 MRI head with face, ears and neck.
TEST(RealHeadAtlas, PosedCopiesOfTheMriHeadHaveNoSpread) {
  REQUIRE_SHARED_DATA();
  expect_no_spread("mri_head", mri_skin());
}

// One test per head: each is 4 comparisons with an automatic frame on both
// scans, a few minutes on 2 cores.
TEST(RealHeadCompare, PosedCopiesOfTheMriHeadCompareAsUnchanged) {
  REQUIRE_SHARED_DATA();
  expect_unchanged("mri_head", mri_skin(), 0);
}

TEST(RealHeadCompare, PosedCopiesOfTheCtHeadCompareAsUnchanged) {
  REQUIRE_SHARED_DATA();
  expect_unchanged("headsq", headsq_skin(), 0);
}

TEST(RealHeadCompare, PosedCopiesOfColin27CompareAsUnchangedOrAreRefused) {
  REQUIRE_SHARED_DATA();
  // Colin27's frame is low in some poses (docs/comparison.md, calibration):
  // measured, 2 of these 3 are refused.
  expect_unchanged("colin27", colin27_skin(), 2);
}

TEST(RealHeadCompare, PosedCopiesOfRealFacesCompareAsUnchangedOrAreRefused) {
  REQUIRE_SHARED_DATA();
  expect_unchanged("composite_face", composite_face(), kComparePoses);
  expect_unchanged("laser_face", laser_face_mm(), kComparePoses);
}

}  // namespace cranio::test
