// The cephalic index on a published reference curve (docs/indices.md,
// "Reference curves"): mean interpolated in age, the bone-equivalent index,
// z and percentile.
#include <cranio/compare.h>
#include <cranio/core/error.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "csv_rows.h"

namespace cranio {
namespace compare_detail {
const std::string& builtin_ci_csv();
}

namespace {

bool parse_row(const std::string& line, double (&v)[3]) {
  std::istringstream in(line);
  std::string cell;
  for (double& x : v) {
    if (!std::getline(in, cell, ',')) return false;
    try {
      std::size_t used = 0;
      x = std::stod(cell, &used);
      if (used == 0 || !std::isfinite(x)) return false;
    } catch (const std::logic_error&) {  // invalid_argument, out_of_range
      return false;
    }
  }
  return !std::getline(in, cell, ',');
}

}  // namespace

GrowthCurve parse_growth_curve(const std::string& text, const std::string& source) {
  GrowthCurve c;
  compare_detail::for_each_csv_row(text, [&](const std::string& line, int number) {
    double v[3];
    if (!parse_row(line, v))
      throw InputError("reference curve line " + std::to_string(number) + " is not three numbers", ErrorContext(source),
                       "rows are: age in years, male value, female value");
    if (!c.age_years.empty() && v[0] <= c.age_years.back())
      throw InputError("reference curve line " + std::to_string(number) + ": ages must ascend", ErrorContext(source));
    c.age_years.push_back(v[0]);
    c.male.push_back(v[1]);
    c.female.push_back(v[2]);
  });
  if (c.age_years.size() < 2) throw InputError("the reference curve has fewer than two rows", ErrorContext(source));
  return c;
}

GrowthCurve builtin_ci_curve() {
  static const GrowthCurve curve = parse_growth_curve(compare_detail::builtin_ci_csv(), "built-in CI.csv");
  return curve;
}

double GrowthCurve::mean_at(double age, const std::string& sex) const {
  const std::vector<double>& y = sex == "M" ? male : female;
  if (!(age >= age_years.front() && age <= age_years.back())) return std::numeric_limits<double>::quiet_NaN();
  std::size_t i = 1;
  while (i + 1 < age_years.size() && age_years[i] < age) ++i;
  const double t = (age - age_years[i - 1]) / (age_years[i] - age_years[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

ReferencePlacement place_cephalic_index(double width_mm, double length_mm, double age_months, const std::string& sex,
                                        const GrowthCurve& curve, const GrowthReferenceOptions& o) {
  ReferencePlacement p;
  p.measured = 100.0 * width_mm / length_mm;
  const double t2 = 2.0 * o.soft_tissue_mm;
  p.bone_equivalent = 100.0 * (width_mm - t2) / (length_mm - t2);
  if (!std::isfinite(p.measured)) {
    p.reason = "the scan gives no cephalic index (no closed cross-section)";
    return p;
  }
  const bool no_age = std::isnan(age_months), no_sex = sex.empty();
  if (no_age || no_sex) {
    const char* missing = no_age && no_sex ? "age and sex" : no_age ? "age" : "sex";
    p.reason = std::string(missing) + " unknown: pass --age-months and --sex to place the index on the curve";
    return p;
  }
  if (sex != "F" && sex != "M") {
    p.reason = "sex must be F or M";
    return p;
  }
  p.age_months = age_months;
  p.sex = sex;
  p.reference_mean = curve.mean_at(age_months / 12.0, sex);
  if (std::isnan(p.reference_mean)) {
    p.reason = "age outside the reference curve (" + std::to_string(curve.age_years.front() * 12.0).substr(0, 4) + "-" +
               std::to_string(static_cast<int>(curve.age_years.back() * 12.0)) + " months)";
    return p;
  }
  p.reference_sd = o.ci_sd;
  p.z = (p.bone_equivalent - p.reference_mean) / o.ci_sd;
  p.percentile = 50.0 * std::erfc(-p.z / std::sqrt(2.0));
  p.placed = true;
  return p;
}

}  // namespace cranio
