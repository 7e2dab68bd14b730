// The standards a clinic reads a head against (docs/indices.md): the WHO
// head circumference-for-age standard against WHO's own centiles, the CHOA
// plagiocephaly levels and the cephalic index classes at their thresholds,
// on generated heads whose shear and width cross them.
#include <gtest/gtest.h>

#include <cranio/clinical_standards.h>
#include <cranio/compare.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "test_support.h"

namespace cranio::test {
namespace {

// A generated head (LPS) in the head frame, about its centroid.
Mesh head_frame_mesh(const Mesh& lps) {
  Mesh m = transformed(lps, lps_to_head(lps.V.colwise().mean().transpose()));
  m.frame = Frame::Head;
  return m;
}

// z of the 3rd and 97th percentiles.
constexpr double kZ97 = 1.880793608;

TEST(ClinicalStandards, WhoHeadCircumferenceGivesTheStandardsOwnCentiles) {
  const LmsTable& who = builtin_who_head_circumference();
  ASSERT_EQ(who.by_sex.at("F").size(), 61u);
  ASSERT_EQ(who.by_sex.at("M").size(), 61u);
  for (const char* sex : {"F", "M"})
    for (double month : {0.0, 12.0, 24.0, 60.0})
      for (double z : {-kZ97, 0.0, kZ97}) {
        const double hc = standard_value_at(z, month, sex, who);
        const StandardPlacement p = place_on_standard(hc, month, sex, who);
        ASSERT_TRUE(p.placed) << p.reason;
        EXPECT_NEAR(p.z, z, 1e-9) << sex << " " << month;
        EXPECT_NEAR(p.percentile, z < 0 ? 3.0 : z > 0 ? 97.0 : 50.0, 1e-6);
        EXPECT_EQ(p.flag, "");  // exactly on P3 / P97: not beyond them
      }
  // WHO's published centiles (P3 / P50 / P97, cm; the daily expanded tables
  // at month x 30.4375 days agree to 0.0011 cm: ../shared/data/README.md).
  struct Row {
    const char* sex;
    double month, p3, p50, p97;
  };
  for (const Row& r : {Row{"M", 0, 32.1, 34.5, 36.9}, Row{"M", 12, 43.6, 46.1, 48.5}, Row{"M", 24, 45.7, 48.3, 50.8},
                       Row{"F", 12, 42.3, 44.9, 47.5}, Row{"F", 24, 44.6, 47.2, 49.8}}) {
    EXPECT_NEAR(standard_value_at(-kZ97, r.month, r.sex, who), r.p3, 0.05) << r.sex << r.month;
    EXPECT_NEAR(standard_value_at(0.0, r.month, r.sex, who), r.p50, 0.05) << r.sex << r.month;
    EXPECT_NEAR(standard_value_at(kZ97, r.month, r.sex, who), r.p97, 0.05) << r.sex << r.month;
  }
  // WHO's M at months 0, 12, 24, as tabulated.
  EXPECT_NEAR(standard_value_at(0.0, 0, "M", who), 34.4618, 1e-9);
  EXPECT_NEAR(standard_value_at(0.0, 12, "F", who), 44.8965, 1e-9);
  // Flags beyond P3 and P97; ages between months are interpolated.
  EXPECT_EQ(place_on_standard(standard_value_at(-2.5, 6, "F", who), 6, "F", who).flag, "below P3");
  EXPECT_EQ(place_on_standard(standard_value_at(2.5, 6.5, "M", who), 6.5, "M", who).flag, "above P97");
  EXPECT_NEAR(place_on_standard(standard_value_at(1.0, 6.5, "M", who), 6.5, "M", who).z, 1.0, 1e-9);
  // Not placed, with the reason: no age, beyond 60 months.
  EXPECT_FALSE(place_on_standard(45.0, std::nan(""), "F", who).placed);
  const StandardPlacement old = place_on_standard(50.0, 72.0, "F", who);
  EXPECT_FALSE(old.placed);
  EXPECT_NE(old.reason.find("0-60 months"), std::string::npos);
}

TEST(ClinicalStandards, ChoaLevelsAndCephalicClassesChangeExactlyAtTheirThresholds) {
  EXPECT_EQ(choa_plagiocephaly_level(0.0), 1);
  EXPECT_EQ(choa_plagiocephaly_level(std::nextafter(3.5, 0.0)), 1);
  EXPECT_EQ(choa_plagiocephaly_level(3.5), 2);
  EXPECT_EQ(choa_plagiocephaly_level(std::nextafter(6.25, 0.0)), 2);
  EXPECT_EQ(choa_plagiocephaly_level(6.25), 3);
  EXPECT_EQ(choa_plagiocephaly_level(8.75), 4);
  EXPECT_EQ(choa_plagiocephaly_level(11.0), 4);
  EXPECT_EQ(choa_plagiocephaly_level(std::nextafter(11.0, 20.0)), 5);
  EXPECT_EQ(cephalic_index_class(std::nextafter(76.0, 0.0)), "dolichocephalic");
  EXPECT_EQ(cephalic_index_class(76.0), "mesocephalic");
  EXPECT_EQ(cephalic_index_class(81.0), "brachycephalic");
  EXPECT_EQ(cephalic_index_class(85.5), "hyperbrachycephalic");
}

// Generated heads sheared more and more (plagiocephaly) cross every CHOA
// threshold; heads made wider cross every CI class. The level and the class
// follow the measured index, and each one is reached.
TEST(ClinicalStandards, ShearedAndWidenedHeadsCrossEveryLevelAndClass) {
  std::set<int> levels;
  double previous = -1.0;
  for (double shear : {0.0, 0.04, 0.08, 0.12, 0.16, 0.2, 0.25}) {
    HeadOptions o;
    o.asymmetry = shear;
    const Mesh head = infant_head(o).mesh;
    const HeadIndices ix = head_indices(head_frame_mesh(head));
    const StandardMeasures m = standard_measures(ix, 6.0, "F");
    EXPECT_GT(m.cvai_percent, previous) << shear;
    previous = m.cvai_percent;
    EXPECT_EQ(m.choa_level, choa_plagiocephaly_level(m.cvai_percent));
    EXPECT_NEAR(m.cva_mm, std::abs(ix.diagonal_left_mm - ix.diagonal_right_mm), 1e-12);
    levels.insert(m.choa_level);
    std::printf("shear %.2f: CVAI %.2f %%, level %d\n", shear, m.cvai_percent, m.choa_level);
  }
  EXPECT_EQ(levels, (std::set<int>{1, 2, 3, 4, 5}));
  std::set<std::string> classes;
  for (double width : {95.0, 102.0, 108.0, 114.0, 120.0}) {
    HeadOptions o;
    o.width_mm = width;
    const HeadIndices ix = head_indices(head_frame_mesh(infant_head(o).mesh));
    const StandardMeasures m = standard_measures(ix, 6.0, "F");
    EXPECT_EQ(m.cephalic_index_class, cephalic_index_class(ix.cephalic_index));
    classes.insert(m.cephalic_index_class);
    std::printf("width %.0f mm: CI %.1f, %s\n", width, ix.cephalic_index, m.cephalic_index_class.c_str());
  }
  EXPECT_EQ(classes.size(), 4u);
}

}  // namespace
}  // namespace cranio::test
