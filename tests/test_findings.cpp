// The findings block: each line's normal range, z and class come from the
// standards it names, and a measure the scan cannot give says why.
#include <gtest/gtest.h>

#include <cranio/pipeline.h>

#include <cmath>

namespace cranio::test {
namespace {

constexpr double kP97 = 1.880793608;  // z of the 97th percentile

// A head of `width` x `length` mm with diagonals d_rp_la (right-posterior to
// left-anterior) and d_lp_ra, circumference hc_mm, for a child of `age`.
CompareRun run_for(double width, double length, double d_rp_la, double d_lp_ra, double hc_mm, double age,
                   const std::string& sex, double pas) {
  CompareRun run;
  HeadIndices& ix = run.comparison.a_indices;
  ix.width_mm = width;
  ix.length_mm = length;
  ix.cephalic_index = 100.0 * width / length;
  ix.diagonal_left_mm = d_rp_la;
  ix.diagonal_right_mm = d_lp_ra;
  ix.cvai = 100.0 * std::abs(d_rp_la - d_lp_ra) / std::max(d_rp_la, d_lp_ra);
  ix.head_circumference_mm = hc_mm;
  ix.volume_ml = 600.0;
  run.comparison.a_scores.PAS = pas;
  run.comparison.changed.thresholds = {0.5};
  run.comparison.changed.ds = {{0.1, 0.1, 0.12, 0.1}};
  run.ci_reference = place_cephalic_index(width, length, age, sex, builtin_ci_curve());
  run.standards = standard_measures(ix, age, sex);
  return run;
}

const Finding& line(const std::vector<Finding>& f, const std::string& measure) {
  for (const Finding& x : f)
    if (x.measure == measure) return x;
  throw std::runtime_error("no finding " + measure);
}

TEST(Findings, EachLineTakesItsRangeAndClassFromItsStandard) {
  // A girl of 12 months: CVAI 100 * 10 / 130 = 7.7 % (CHOA level 3), right-back diagonal shorter, PAS > 0.
  const CompareRun run = run_for(118.0, 140.0, 120.0, 130.0, 450.0, 12.0, "F", 0.02);
  const std::vector<Finding> f = comparison_findings(run);
  ASSERT_EQ(f.size(), 7u);
  EXPECT_EQ(f[0].measure, "CVAI");
  const Finding& cvai = line(f, "CVAI");
  EXPECT_NEAR(cvai.value, 100.0 * 10.0 / 130.0, 1e-9);
  EXPECT_TRUE(cvai.outside_normal);
  EXPECT_EQ(cvai.normal_high, kChoaNormalBelowCvai);
  EXPECT_NE(cvai.sentence.find("Right posterior flattening, moderate"), std::string::npos) << cvai.sentence;
  EXPECT_NE(cvai.severity.find("level 3"), std::string::npos) << cvai.severity;
  // The same head with PAS pointing to the left back: the sentence names only the diagonal.
  const std::vector<Finding> g = comparison_findings(run_for(118.0, 140.0, 120.0, 130.0, 450.0, 12.0, "F", -0.02));
  EXPECT_NE(line(g, "CVAI").sentence.find("right-back to left-front diagonal"), std::string::npos);
  // Head circumference: the normal range is WHO's own P3 and P97 at 12 months for girls.
  const Finding& hc = line(f, "head circumference");
  EXPECT_NEAR(hc.normal_low, standard_value_at(-kP97, 12.0, "F", builtin_who_head_circumference()), 1e-6);
  EXPECT_NEAR(hc.normal_high, standard_value_at(kP97, 12.0, "F", builtin_who_head_circumference()), 1e-6);
  EXPECT_EQ(hc.z, run.standards.head_circumference_who.z);
  EXPECT_EQ(hc.outside_normal, hc.value < hc.normal_low || hc.value > hc.normal_high);
  // Cephalic index: the range is the curve's P3-P97 in skin terms, the z the curve's.
  const Finding& ci = line(f, "cephalic index");
  const ReferencePlacement& p = run.ci_reference;
  const double shift = p.measured - p.bone_equivalent;
  EXPECT_NEAR(ci.normal_low, p.reference_mean - kP97 * p.reference_sd + shift, 1e-6);
  EXPECT_NEAR(ci.normal_high, p.reference_mean + kP97 * p.reference_sd + shift, 1e-6);
  EXPECT_EQ(ci.z, p.z);
  EXPECT_EQ(ci.severity, cephalic_index_class(ci.value));
  EXPECT_NEAR(line(f, "changed area DS(H)").value, 12.0, 1e-9);
}

TEST(Findings, ASmallHeadIsFlaggedBelowP3AndAMissingAgeIsSaid) {
  const double p3_cm = standard_value_at(-kP97, 6.0, "M", builtin_who_head_circumference());
  const std::vector<Finding> f = comparison_findings(run_for(110, 130, 125, 125, 10.0 * p3_cm - 10.0, 6.0, "M", 0));
  const Finding& hc = line(f, "head circumference");
  EXPECT_TRUE(hc.outside_normal);
  EXPECT_NE(hc.severity.find("microcephaly"), std::string::npos) << hc.severity;
  EXPECT_LT(hc.percentile, 3.0);
  EXPECT_FALSE(line(f, "CVAI").outside_normal);
  EXPECT_NE(line(f, "CVAI").sentence.find("No plagiocephaly"), std::string::npos);
  const std::vector<Finding> no_age = comparison_findings(run_for(110, 130, 125, 125, 440, NAN, "", 0));
  EXPECT_FALSE(std::isfinite(line(no_age, "head circumference").z));
  EXPECT_NE(line(no_age, "head circumference").sentence.find("not on the WHO standard"), std::string::npos);
  EXPECT_NE(line(no_age, "cephalic index").sentence.find("not placed"), std::string::npos);
}

TEST(Findings, AnOpenScanKeepsEveryLineAndSaysWhy) {
  CompareRun run = run_for(110, 130, 125, 125, 440, 6.0, "F", 0);
  HeadIndices& ix = run.comparison.a_indices;
  for (double* x : {&ix.cephalic_index, &ix.cvai, &ix.head_circumference_mm, &ix.volume_ml}) *x = NAN;
  for (const char* k : {"cephalic_index", "cvai", "head_circumference_mm", "volume_ml"})
    ix.unavailable[k] = "no closed axial cross-section";
  run.standards = standard_measures(ix, 6.0, "F");
  const std::vector<Finding> f = comparison_findings(run);
  ASSERT_EQ(f.size(), 7u);
  for (const char* m : {"CVAI", "cephalic index", "head circumference", "volume above the measurement plane"}) {
    EXPECT_FALSE(std::isfinite(line(f, m).value)) << m;
    EXPECT_NE(line(f, m).sentence.find("no closed axial cross-section"), std::string::npos) << line(f, m).sentence;
    EXPECT_FALSE(line(f, m).outside_normal) << m;
  }
}

}  // namespace
}  // namespace cranio::test
