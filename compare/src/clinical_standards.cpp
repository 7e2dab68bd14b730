// The WHO head circumference standard (LMS) and the CHOA plagiocephaly
// levels (docs/indices.md gives the sources).
#include <cranio/clinical_standards.h>
#include <cranio/core/error.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "csv_rows.h"

namespace cranio {
namespace compare_detail {
const std::string& builtin_who_hc_csv();
}  // namespace compare_detail

namespace {

double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

// The table's L, M, S at `age` (months), linearly between its rows.
bool lms_at(const std::vector<LmsRow>& rows, double age, LmsRow& out) {
  if (rows.empty() || age < rows.front().age_months || age > rows.back().age_months) return false;
  auto hi = std::lower_bound(rows.begin(), rows.end(), age, [](const LmsRow& r, double a) { return r.age_months < a; });
  if (hi == rows.begin()) {
    out = *hi;
    return true;
  }
  const LmsRow& b = *hi;
  const LmsRow& a = *(hi - 1);
  const double t = (age - a.age_months) / (b.age_months - a.age_months);
  out = {age, a.L + t * (b.L - a.L), a.M + t * (b.M - a.M), a.S + t * (b.S - a.S)};
  return true;
}

}  // namespace

LmsTable parse_lms_table(const std::string& csv, const std::string& source, const std::string& name,
                         const std::string& unit) {
  LmsTable t;
  t.name = name;
  t.unit = unit;
  compare_detail::for_each_csv_row(csv, [&](const std::string& line, int number) {
    std::istringstream row(line);
    std::string sex, field;
    std::vector<double> v;
    std::getline(row, sex, ',');
    while (std::getline(row, field, ',')) {
      try {
        v.push_back(std::stod(field));
      } catch (const std::logic_error&) {  // invalid_argument, out_of_range
        v.clear();
        break;
      }
    }
    if ((sex != "F" && sex != "M") || v.size() != 4 || !(v[2] > 0.0) || !(v[3] > 0.0))
      throw InputError("malformed LMS row (sex,age_months,L,M,S expected)",
                       {source, {}, "line " + std::to_string(number)});
    std::vector<LmsRow>& rows = t.by_sex[sex];
    if (!rows.empty() && v[0] <= rows.back().age_months)
      throw InputError("ages do not ascend", {source, {}, "line " + std::to_string(number)});
    rows.push_back({v[0], v[1], v[2], v[3]});
  });
  if (t.by_sex.size() != 2) throw InputError("the table needs rows for F and M", {source});
  return t;
}

const LmsTable& builtin_who_head_circumference() {
  static const LmsTable t = parse_lms_table(compare_detail::builtin_who_hc_csv(), "who_head_circumference_for_age.csv",
                                            "WHO head circumference-for-age", "cm");
  return t;
}

StandardPlacement place_on_standard(double value, double age_months, const std::string& sex, const LmsTable& table,
                                    const StandardOptions& options) {
  StandardPlacement p;
  p.value = value;
  p.age_months = age_months;
  p.sex = sex;
  if (std::isnan(age_months) || sex.empty()) {
    p.reason = "no age or sex: pass --age-months and --sex";
    return p;
  }
  const auto rows = table.by_sex.find(sex);
  LmsRow lms;
  if (rows == table.by_sex.end() || !lms_at(rows->second, age_months, lms)) {
    p.reason =
        "the " + table.name + " standard covers " + (rows == table.by_sex.end() ? "F and M only" : "0-60 months");
    return p;
  }
  if (!(value > 0.0)) {
    p.reason = "no value";
    return p;
  }
  p.L = lms.L;
  p.M = lms.M;
  p.S = lms.S;
  p.z = std::abs(lms.L) < 1e-12 ? std::log(value / lms.M) / lms.S
                                : (std::pow(value / lms.M, lms.L) - 1.0) / (lms.L * lms.S);
  p.percentile = 100.0 * normal_cdf(p.z);
  if (p.percentile < options.low_percentile)
    p.flag = "below P" + std::to_string(static_cast<int>(options.low_percentile));
  if (p.percentile > options.high_percentile)
    p.flag = "above P" + std::to_string(static_cast<int>(options.high_percentile));
  p.placed = true;
  return p;
}

double z_of_percentile(double percentile) {
  // Bisection on Phi: exact to 1e-12 in 100 steps, no table.
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (100.0 * normal_cdf(mid) < percentile ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double standard_value_at(double z, double age_months, const std::string& sex, const LmsTable& table) {
  const auto rows = table.by_sex.find(sex);
  LmsRow lms;
  if (rows == table.by_sex.end() || !lms_at(rows->second, age_months, lms)) return std::nan("");
  if (std::abs(lms.L) < 1e-12) return lms.M * std::exp(z * lms.S);
  return lms.M * std::pow(1.0 + lms.L * lms.S * z, 1.0 / lms.L);
}

int choa_plagiocephaly_level(double cvai) {
  if (cvai < kChoaLevelStarts[0]) return 1;
  if (cvai < kChoaLevelStarts[1]) return 2;
  if (cvai < kChoaLevelStarts[2]) return 3;
  if (cvai <= kChoaLevelStarts[3]) return 4;
  return 5;
}

std::string choa_level_text(int level) {
  switch (level) {
    case 1:
      return "level 1: within normal limits";
    case 2:
      return "level 2: mild (repositioning)";
    case 3:
      return "level 3: moderate (repositioning, or a helmet by age)";
    case 4:
      return "level 4: severe (a helmet)";
    default:
      return "level 5: very severe (a helmet)";
  }
}

std::string cephalic_index_class(double ci) {
  if (ci < 76.0) return "dolichocephalic";
  if (ci < 81.0) return "mesocephalic";
  if (ci < 85.5) return "brachycephalic";
  return "hyperbrachycephalic";
}

}  // namespace cranio
