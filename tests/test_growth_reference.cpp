// The cephalic index on the reference curve: the curve
// read and interpolated in age, the bone-equivalent index, z and percentile
// against values worked out by hand, the built-in curve equal to the
// bundled data, and compare saying "not placed" when age or sex is unknown.
#include <gtest/gtest.h>

#include <cranio/compare.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace cranio::test {
namespace {

const char* kCurve =
    "Age (years),CI male,CI female\n"
    "0,84.79,83.58\n"
    "0.1,84.33,83.24\n"
    "0.5,82.82,81.99\n";

TEST(GrowthReference, CurveIsInterpolatedLinearlyInAge) {
  const GrowthCurve c = parse_growth_curve(kCurve, "test");
  EXPECT_NEAR(c.mean_at(0.05, "M"), (84.79 + 84.33) / 2.0, 1e-12);
  EXPECT_NEAR(c.mean_at(0.3, "F"), 83.24 + 0.5 * (81.99 - 83.24), 1e-12);
  EXPECT_NEAR(c.mean_at(0.0, "F"), 83.58, 1e-12);
  EXPECT_NEAR(c.mean_at(0.5, "M"), 82.82, 1e-12);
  EXPECT_TRUE(std::isnan(c.mean_at(0.6, "M")));
  EXPECT_TRUE(std::isnan(c.mean_at(-0.1, "F")));
}

TEST(GrowthReference, MalformedCurvesAreRefusedWithTheLine) {
  try {
    (void)parse_growth_curve("Age,CI male,CI female\n0,84,83\n0.1,x,83\n", "bad.csv");
    FAIL() << "accepted a bad number";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_growth_curve("Age,CI male,CI female\n0.2,84,83\n0.1,84,83\n", "b"), InputError);
  EXPECT_THROW((void)parse_growth_curve("Age,CI male,CI female\n0.2,84\n", "b"), InputError);
  EXPECT_THROW((void)parse_growth_curve("Age,CI male,CI female\n", "b"), InputError);
}

TEST(GrowthReference, BuiltInCurveIsTheBundledData) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data missing: the built-in curve is not compared with it";
  const GrowthCurve bundled = parse_growth_curve(read_file(shared_data() / "normative-growth" / "CI.csv"), "CI.csv");
  const GrowthCurve built = builtin_ci_curve();
  ASSERT_EQ(built.age_years.size(), bundled.age_years.size());
  EXPECT_EQ(built.male, bundled.male);
  EXPECT_EQ(built.female, bundled.female);
  EXPECT_EQ(built.age_years.size(), 101U);  // 0 to 10 years in 0.1-year steps
}

TEST(GrowthReference, PlacementMatchesHandWorkedValues) {
  const GrowthCurve c = parse_growth_curve(kCurve, "test");
  GrowthReferenceOptions o;
  o.ci_sd = 5.0;
  o.soft_tissue_mm = 3.0;
  // 6 months female: mean 81.99. Skin width 110, length 130: bone
  // equivalent 100 * 104 / 124 = 83.871; z = (83.871 - 81.99) / 5.
  const ReferencePlacement p = place_cephalic_index(110.0, 130.0, 6.0, "F", c, o);
  ASSERT_TRUE(p.placed) << p.reason;
  EXPECT_NEAR(p.measured, 100.0 * 110.0 / 130.0, 1e-9);
  EXPECT_NEAR(p.bone_equivalent, 100.0 * 104.0 / 124.0, 1e-9);
  EXPECT_NEAR(p.reference_mean, 81.99, 1e-9);
  const double z = (100.0 * 104.0 / 124.0 - 81.99) / 5.0;
  EXPECT_NEAR(p.z, z, 1e-9);
  EXPECT_NEAR(p.percentile, 100.0 * 0.5 * std::erfc(-z / std::sqrt(2.0)), 1e-9);
  // One SD above the mean is the 84.13th percentile.
  const double w = 0.01 * (81.99 + 5.0) * 124.0 + 6.0;
  EXPECT_NEAR(place_cephalic_index(w, 130.0, 6.0, "F", c, o).percentile, 84.134, 1e-3);
}

TEST(GrowthReference, UnknownAgeOrSexIsSaidNotGuessed) {
  const GrowthCurve c = builtin_ci_curve();
  const ReferencePlacement none = place_cephalic_index(110, 130, std::nan(""), "", c);
  EXPECT_FALSE(none.placed);
  EXPECT_NE(none.reason.find("age and sex unknown"), std::string::npos) << none.reason;
  EXPECT_NE(none.reason.find("--age-months"), std::string::npos);
  EXPECT_NE(place_cephalic_index(110, 130, 5.0, "", c).reason.find("sex unknown"), std::string::npos);
  EXPECT_NE(place_cephalic_index(110, 130, std::nan(""), "M", c).reason.find("age unknown"), std::string::npos);
  EXPECT_FALSE(place_cephalic_index(110, 130, 200.0, "M", c).placed);  // beyond 10 years
}

// Through the comparison: metrics.json carries the placement of scan a.
TEST(GrowthReference, CompareReportsThePlacementOrWhyNot) {
  ScratchDir dir;
  HeadOptions h;
  h.vertices = 4000;
  write_mesh(infant_head(h).clean, dir / "a.ply");
  write_mesh(infant_head(h).clean, dir / "b.ply");
  cranio::Run run;
  run.settings = resolve_settings("default", std::nullopt);
  CompareRequest rq;
  rq.a = (dir / "a.ply").string();
  rq.b = (dir / "b.ply").string();
  rq.out_dir = dir / "unknown";
  (void)run_compare(rq, run);
  const auto m = nlohmann::json::parse(read_file(dir / "unknown" / "metrics.json"));
  const auto& ref = m["a"]["indices"]["cephalic_index_reference"];
  EXPECT_FALSE(ref["placed"].get<bool>());
  EXPECT_NE(ref["reason"].get<std::string>().find("--sex"), std::string::npos);
  EXPECT_FALSE(ref.contains("z"));

  rq.out_dir = dir / "known";
  rq.age_months = 4.0;
  rq.sex = "M";
  const CompareRun r = run_compare(rq, run);
  const auto k = nlohmann::json::parse(read_file(dir / "known" / "metrics.json"));
  const auto& placed = k["a"]["indices"]["cephalic_index_reference"];
  ASSERT_TRUE(placed["placed"].get<bool>());
  const HeadIndices& ix = r.comparison.a_indices;
  const double bone = 100.0 * (ix.width_mm - 6.0) / (ix.length_mm - 6.0);
  const double mean = builtin_ci_curve().mean_at(4.0 / 12.0, "M");
  EXPECT_NEAR(placed["bone_equivalent"].get<double>(), bone, 1e-9);
  EXPECT_NEAR(placed["reference_mean"].get<double>(), mean, 1e-9);
  EXPECT_NEAR(placed["z"].get<double>(), (bone - mean) / 7.06, 1e-9);
  EXPECT_NE(placed["convention"].get<std::string>().find("cranial bone"), std::string::npos);
  // The skin index read back is the one the indices report.
  EXPECT_NEAR(placed["measured_skin"].get<double>(), ix.cephalic_index, 1e-9);
}

// The command line prints the placement, or why there is none.
TEST(GrowthReference, CompareCommandPrintsThePlacement) {
  ScratchDir dir;
  HeadOptions h;
  h.vertices = 3000;
  write_mesh(infant_head(h).clean, dir / "a.ply");
  write_mesh(infant_head(h).clean, dir / "b.ply");
  const std::string ab = (dir / "a.ply").string() + " " + (dir / "b.ply").string();
  const RunResult known = run_cranio("compare " + ab + " -o " + (dir / "k").string() + " --age-months 4 --sex M");
  ASSERT_EQ(known.exit_code, 0) << known.err;
  EXPECT_NE(known.out.find("bone-equivalent; reference"), std::string::npos) << known.out;
  EXPECT_NE(known.out.find("percentile"), std::string::npos) << known.out;
  const RunResult unknown = run_cranio("compare " + ab + " -o " + (dir / "u").string());
  ASSERT_EQ(unknown.exit_code, 0) << unknown.err;
  EXPECT_NE(unknown.out.find("CI not placed on the reference curve: age and sex unknown"), std::string::npos)
      << unknown.out;
}

}  // namespace
}  // namespace cranio::test
