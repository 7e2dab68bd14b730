// Published standards a clinic reads a head's measures against
// (docs/indices.md): the WHO head circumference-for-age standard and the
// Children's Healthcare of Atlanta (CHOA) plagiocephaly scale.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

namespace cranio {

// A growth standard in LMS form (Cole 1990) by sex and age in months.
struct LmsRow {
  double age_months = 0.0, L = 1.0, M = 0.0, S = 0.0;
};
struct LmsTable {
  std::string name;                                   // e.g. "WHO head circumference-for-age"
  std::string unit;                                   // of M, e.g. "cm"
  std::map<std::string, std::vector<LmsRow>> by_sex;  // "F", "M"; ascending ages
};
// Parses "sex,age_months,L,M,S" rows (a header line first). Throws
// InputError naming the line for a malformed table.
LmsTable parse_lms_table(const std::string& csv_text, const std::string& source, const std::string& name,
                         const std::string& unit);
// The WHO head circumference-for-age standard, 0-60 months, compiled in
// (data/normative-growth/who_head_circumference_for_age.csv).
const LmsTable& builtin_who_head_circumference();

struct StandardOptions {
  double low_percentile = 3.0;    // below: flagged (microcephaly for head circumference)
  double high_percentile = 97.0;  // above: flagged (macrocephaly)
};

// A measure placed on an LMS standard: z = ((x / M)^L - 1) / (L S), with L,
// M and S interpolated linearly between the table's months.
struct StandardPlacement {
  bool placed = false;
  std::string reason;  // when not placed: why
  double value = 0.0, age_months = 0.0;
  std::string sex;
  double L = 1.0, M = 0.0, S = 0.0;
  double z = std::numeric_limits<double>::quiet_NaN();
  double percentile = std::numeric_limits<double>::quiet_NaN();
  std::string flag;  // "below P3", "above P97" or empty
};
// value in the table's unit. Not placed (with the reason) without an age or
// sex, or outside the table's ages; nothing is extrapolated.
StandardPlacement place_on_standard(double value, double age_months, const std::string& sex, const LmsTable& table,
                                    const StandardOptions& options = {});
// z of a percentile (0-100) of the standard normal: the inverse of 100 Phi.
double z_of_percentile(double percentile);
// The value at z for this age and sex (the standard's own centiles).
double standard_value_at(double z, double age_months, const std::string& sex, const LmsTable& table);

// CHOA plagiocephaly severity level (1-5) of a cranial vault asymmetry
// index in %: 1 below 3.5, 2 from 3.5, 3 from 6.25, 4 from 8.75, 5 above 11.
int choa_plagiocephaly_level(double cvai_percent);
// Where levels 2, 3, 4 and 5 start (CVAI %; level 5 is above 11, level 4
// includes 11). Level 1 ("within normal limits") ends at the first.
inline constexpr double kChoaLevelStarts[4] = {3.5, 6.25, 8.75, 11.0};
inline constexpr double kChoaNormalBelowCvai = kChoaLevelStarts[0];
// "level 3 (moderate)"-style text of a level, with CHOA's recommendation.
std::string choa_level_text(int level);

// The cephalic index's class (Martin and Saller's anthropometric bands):
// dolichocephalic below 76, mesocephalic 76 to 81, brachycephalic 81 to
// 85.5, hyperbrachycephalic from 85.5.
std::string cephalic_index_class(double cephalic_index);

}  // namespace cranio
