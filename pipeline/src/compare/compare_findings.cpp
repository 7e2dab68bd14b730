// The findings block (docs/report.md): each of scan a's measures with its
// normal range for age and sex, z-score, percentile, severity class and
// one plain sentence, in the order a clinic reads them.
#include <cranio/pipeline.h>

#include "outputs.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace cranio {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

Finding finding(const std::string& measure, double value, const std::string& unit) {
  Finding f;
  f.measure = measure;
  f.value = value;
  f.unit = unit;
  return f;
}

std::string unavailable_reason(const HeadIndices& ix, const std::string& key) {
  const auto it = ix.unavailable.find(key);
  return it == ix.unavailable.end() ? std::string("not measured") : it->second;
}

std::string children(const std::string& sex, double age_months) {
  return std::string(sex == "F" ? "girls" : "boys") + " of " + format("%.0f", age_months) + " months";
}

std::string severity_word(int choa_level) {
  static const char* kWords[] = {"", "none", "mild", "moderate", "severe", "very severe"};
  return kWords[std::clamp(choa_level, 0, 5)];
}

// Which side the CVAI's shorter diagonal and the posterior score point to.
std::string asymmetry_side(const HeadIndices& ix, const FlatnessScores& f) {
  const bool rp_short = ix.diagonal_left_mm < ix.diagonal_right_mm;  // right-posterior to left-anterior
  if (rp_short && f.PAS > 0) return "Right posterior flattening";
  if (!rp_short && f.PAS < 0) return "Left posterior flattening";
  return rp_short ? "Asymmetry along the right-back to left-front diagonal (the shorter one)"
                  : "Asymmetry along the left-back to right-front diagonal (the shorter one)";
}

Finding cvai_finding(const CompareRun& run) {
  const StandardMeasures& m = run.standards;
  Finding f = finding("CVAI", m.cvai_percent, "%");
  f.normal_low = 0.0;
  f.normal_high = kChoaNormalBelowCvai;
  f.normal_range = format("below %.1f %% (CHOA level 1)", kChoaNormalBelowCvai);
  if (m.choa_level == 0) {
    f.sentence = "CVAI unavailable: " + unavailable_reason(run.comparison.a_indices, "cvai") + ".";
    return f;
  }
  f.severity = "CHOA " + choa_level_text(m.choa_level);
  f.outside_normal = m.choa_level >= 2;
  const std::string values =
      format("CVAI %.1f %% (CHOA level %.0f), CVA %.1f mm", m.cvai_percent, m.choa_level, m.cva_mm);
  f.sentence = m.choa_level == 1 ? "No plagiocephaly by the vault diagonals: " + values + "."
                                 : asymmetry_side(run.comparison.a_indices, run.comparison.a_scores) + ", " +
                                       severity_word(m.choa_level) + ": " + values + ".";
  return f;
}

Finding ci_finding(const CompareRun& run, const StandardOptions& o) {
  const StandardMeasures& m = run.standards;
  const ReferencePlacement& p = run.ci_reference;
  Finding f = finding("cephalic index", m.cephalic_index, "");
  if (!std::isfinite(m.cephalic_index)) {
    f.sentence = "Cephalic index unavailable: " + unavailable_reason(run.comparison.a_indices, "cephalic_index") + ".";
    return f;
  }
  f.severity = m.cephalic_index_class;
  const std::string value = format("CI %.1f", m.cephalic_index);
  if (!p.placed) {
    f.sentence = value + " (" + m.cephalic_index_class + "); not placed for age and sex: " + p.reason + ".";
    return f;
  }
  // The curve is on bone: its range is shown in the skin's terms by adding
  // back the difference between the skin index and its bone equivalent.
  const double skin_minus_bone = p.measured - p.bone_equivalent;
  f.normal_low = p.reference_mean + z_of_percentile(o.low_percentile) * p.reference_sd + skin_minus_bone;
  f.normal_high = p.reference_mean + z_of_percentile(o.high_percentile) * p.reference_sd + skin_minus_bone;
  f.normal_range = format("%.1f-%.1f", f.normal_low, f.normal_high) + " (P" + format("%.0f", o.low_percentile) + "-P" +
                   format("%.0f", o.high_percentile) + " for " + children(p.sex, p.age_months) + ", cuMIP)";
  f.z = p.z;
  f.percentile = p.percentile;
  f.outside_normal = p.percentile < o.low_percentile || p.percentile > o.high_percentile;
  const std::string where = f.outside_normal
                                ? (p.z > 0 ? "broader than the normal range" : "longer than the normal range")
                                : "within the normal range";
  f.sentence = "Head shape " + m.cephalic_index_class + ", " + where + ": " + value +
               format(", z %+.2f (P%.0f) for ", p.z, p.percentile) + children(p.sex, p.age_months) + ".";
  return f;
}

Finding hc_finding(const CompareRun& run, const StandardOptions& o) {
  const StandardPlacement& hc = run.standards.head_circumference_who;
  Finding f = finding("head circumference", run.comparison.a_indices.head_circumference_mm / 10.0, "cm");
  if (!std::isfinite(f.value)) {
    f.sentence =
        "Head circumference unavailable: " + unavailable_reason(run.comparison.a_indices, "head_circumference_mm") +
        ".";
    return f;
  }
  if (!hc.placed) {
    f.sentence = format("Head circumference %.1f cm; not on the WHO standard: ", f.value) + hc.reason + ".";
    return f;
  }
  f.normal_low =
      standard_value_at(z_of_percentile(o.low_percentile), hc.age_months, hc.sex, builtin_who_head_circumference());
  f.normal_high =
      standard_value_at(z_of_percentile(o.high_percentile), hc.age_months, hc.sex, builtin_who_head_circumference());
  f.normal_range = format("%.1f-%.1f cm", f.normal_low, f.normal_high) + " (WHO P" + format("%.0f", o.low_percentile) +
                   "-P" + format("%.0f", o.high_percentile) + " for " + children(hc.sex, hc.age_months) + ")";
  f.z = hc.z;
  f.percentile = hc.percentile;
  f.outside_normal = !hc.flag.empty();
  f.severity = hc.flag.empty() ? "within the normal range"
               : hc.z < 0      ? hc.flag + ", screen for microcephaly"
                               : hc.flag + ", screen for macrocephaly";
  f.sentence =
      format("Head circumference %.1f cm, z %+.2f (P%.0f) on the WHO standard for ", f.value, hc.z, hc.percentile) +
      children(hc.sex, hc.age_months) + ": " + f.severity + ".";
  return f;
}

Finding score_finding(const std::string& name, double value, const char* flatter_if_negative,
                      const char* flatter_if_positive) {
  Finding f = finding(name, value, "");
  f.normal_range = "no published range";
  // Below the printed precision no side is named.
  f.sentence = std::abs(value) < 0.0005
                   ? name + format(" %+.3f: neither side is flatter.", value)
                   : name + format(" %+.3f: ", value) + (value < 0 ? flatter_if_negative : flatter_if_positive) +
                         " is flatter (thesis 3.14's sign).";
  return f;
}

Finding volume_finding(const HeadIndices& ix) {
  Finding f = finding("volume above the measurement plane", ix.volume_ml, "mL");
  f.normal_range = "none: this is not intracranial volume";
  f.sentence = std::isfinite(ix.volume_ml)
                   ? format("Head volume above the measurement plane %.0f mL (skin surface; not intracranial volume).",
                            ix.volume_ml)
                   : "Head volume unavailable: " + unavailable_reason(ix, "volume_ml") + ".";
  return f;
}

// "the right back", "the front", "the top": where a vertex of a head lies.
std::string region(const Mesh& m, Eigen::Index v) {
  const Eigen::RowVector3d lo = m.V.colwise().minCoeff(), hi = m.V.colwise().maxCoeff();
  const Eigen::RowVector3d c = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  const Eigen::RowVector3d p = m.V.row(v) - c;
  constexpr double kSide = 0.25;  // beyond a quarter of the half-width from the middle: a side
  std::string side = std::abs(p.x()) > kSide * half.x() ? (p.x() > 0 ? "left" : "right") : "";
  std::string ap = std::abs(p.z()) > kSide * half.z() ? (p.z() > 0 ? "front" : "back") : "";
  if (side.empty() && ap.empty()) return "the top";
  return "the " + side + (side.empty() || ap.empty() ? "" : " ") + ap;
}

Finding atlas_finding(const AtlasComparison& a, const StandardOptions& o) {
  Finding f = finding("deviation from the atlas mean", kNaN, "mm");
  const CoveredRange d = covered_range(a.deviation.signed_distance_mm);
  if (d.count == 0) {
    f.sentence = "The surface covers none of the atlas " + a.bin + " mean: no deviation measured.";
    return f;
  }
  const bool inside = std::abs(d.min) >= std::abs(d.max);
  const Eigen::Index at = inside ? d.argmin : d.argmax;
  f.value = inside ? d.min : d.max;
  f.z = a.deviation.z(at);
  const double z_low = z_of_percentile(o.low_percentile), z_high = z_of_percentile(o.high_percentile);
  f.normal_range = "atlas " + a.bin + " (" + std::to_string(a.members) + " members): z " + format("%+.2f", z_low) +
                   " to " + format("%+.2f", z_high) + " (P" + format("%.0f", o.low_percentile) + "-P" +
                   format("%.0f", o.high_percentile) + ")";
  f.percentile = 50.0 * std::erfc(-f.z / std::sqrt(2.0));
  f.outside_normal = f.z < z_low || f.z > z_high;
  f.sentence = "Largest deviation from the atlas " + a.bin + " mean: " + format("%.1f mm ", std::abs(f.value)) +
               (inside ? "inside (flatter)" : "outside (fuller)") + " at " + region(a.moved.mesh, at) +
               format(", z %+.1f.", f.z);
  return f;
}

Finding change_finding(const Comparison& c) {
  Finding f = finding("changed area DS(H)", kNaN, "%");
  for (std::size_t i = 0; i < c.changed.thresholds.size(); ++i)
    if (std::abs(c.changed.thresholds[i] - 0.5) < 1e-9) f.value = 100.0 * c.changed.ds[i][2];
  f.normal_range = "no published range";
  f.sentence =
      std::isfinite(f.value)
          ? format("Changed area between a and b: %.1f %% of a's surface (DS(H) at t = 0.5, thesis 3.16).", f.value)
          : "Changed area: DS at t = 0.5 not computed ([compare.ds] thresholds).";
  return f;
}

// The finding's measure among the atlas bin's members (docs/indices.md,
// "Among the atlas bin"). A measure without a published range (PAS, AS,
// the volume: `normal_range_from_bin`) takes the bin's as its normal range.
void add_bin_range(Finding& f, const BinPlacement& p, const char* pattern, bool normal_range_from_bin,
                   const StandardOptions& o) {
  f.bin = p;
  if (!p.placed()) {
    f.sentence += " The atlas bin " + p.bin + " has " + std::to_string(p.members) +
                  " member(s) that give it: too few for a range (at least " +
                  std::to_string(std::max(p.min_members, 2)) + ").";
    return;
  }
  const std::string unit = f.unit.empty() ? "" : (f.unit == "%" ? " %" : " " + f.unit);
  std::string text = " Among the " + std::to_string(p.members) + " members of the atlas bin " + p.bin + ": mean " +
                     format(pattern, p.mean) + " +/- " + format(pattern, p.sd) + unit + ", z " + format("%+.1f", p.z) +
                     ", above " + std::to_string(p.below) + " of them";
  if (std::isfinite(f.value) && format(pattern, f.value) != format(pattern, p.value))
    text += " (" + format(pattern, p.value) + unit + " as they are measured, without the face)";
  f.sentence += text + ".";
  if (!normal_range_from_bin) return;  // the published range stays the normal range
  const double z_low = z_of_percentile(o.low_percentile), z_high = z_of_percentile(o.high_percentile);
  f.normal_low = p.mean + z_low * p.sd;
  f.normal_high = p.mean + z_high * p.sd;
  f.normal_range = format(pattern, f.normal_low) + " to " + format(pattern, f.normal_high) + unit + " (atlas bin " +
                   p.bin + ", P" + format("%.0f", o.low_percentile) + "-P" + format("%.0f", o.high_percentile) + ")";
  f.z = p.z;
  f.percentile = p.percentile;
  f.outside_normal = p.z < z_low || p.z > z_high;
  f.severity = f.outside_normal ? "outside the atlas bin's range" : "within the atlas bin's range";
}

void add_bin_ranges(std::vector<Finding>& findings, const AtlasComparison& a, const StandardOptions& o) {
  struct Key {
    std::string name;            // head_measure_values' name
    const char* pattern;         // as the value is printed
    bool normal_range_from_bin;  // no published range
  };
  static const std::map<std::string, Key> kKeys{
      {"CVAI", {"cvai_percent", "%.1f", false}},
      {"cephalic index", {"cephalic_index", "%.1f", false}},
      {"head circumference", {"head_circumference_cm", "%.1f", false}},
      {"Posterior asymmetry PAS", {"PAS", "%+.3f", true}},
      {"Anterior asymmetry AS", {"AS", "%+.3f", true}},
      {"volume above the measurement plane", {"volume_ml", "%.0f", true}},
  };
  for (Finding& f : findings) {
    const auto key = kKeys.find(f.measure);
    if (key == kKeys.end()) continue;
    const auto p = a.ranges.find(key->second.name);
    if (p != a.ranges.end()) add_bin_range(f, p->second, key->second.pattern, key->second.normal_range_from_bin, o);
  }
}

}  // namespace

std::vector<Finding> comparison_findings(const CompareRun& run, const StandardOptions& o) {
  const Comparison& c = run.comparison;
  std::vector<Finding> out{cvai_finding(run), ci_finding(run, o), hc_finding(run, o)};
  out.push_back(score_finding("Posterior asymmetry PAS", c.a_scores.PAS, "the left back", "the right back"));
  out.push_back(score_finding("Anterior asymmetry AS", c.a_scores.AS, "the left front", "the right front"));
  out.push_back(volume_finding(c.a_indices));
  out.push_back(run.atlas ? atlas_finding(*run.atlas, o) : change_finding(c));
  if (run.atlas) add_bin_ranges(out, *run.atlas, o);
  return out;
}

void to_json(nlohmann::json& j, const Finding& f) {
  j = {{"measure", f.measure},
       {"value", pipeline_detail::finite_or_null(f.value)},
       {"unit", f.unit},
       {"normal_low", pipeline_detail::finite_or_null(f.normal_low)},
       {"normal_high", pipeline_detail::finite_or_null(f.normal_high)},
       {"normal_range", f.normal_range},
       {"z", pipeline_detail::finite_or_null(f.z)},
       {"percentile", pipeline_detail::finite_or_null(f.percentile)},
       {"severity", f.severity},
       {"outside_normal", f.outside_normal},
       {"sentence", f.sentence}};
  if (f.bin) j["atlas_bin"] = *f.bin;
}

}  // namespace cranio
