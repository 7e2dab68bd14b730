// Scan a's measures on the standards clinics use (docs/indices.md): CVAI
// with its CHOA level, CVA in mm, the cephalic index's class, and head
// circumference on the WHO standard for age and sex.
#include <cranio/pipeline.h>

#include "outputs.h"

#include <cmath>
#include <cstdio>

namespace cranio {

StandardMeasures standard_measures(const HeadIndices& ix, double age_months, const std::string& sex) {
  StandardMeasures m;
  m.cvai_percent = ix.cvai;
  m.cva_mm = std::abs(ix.diagonal_left_mm - ix.diagonal_right_mm);
  if (std::isfinite(ix.cvai)) m.choa_level = choa_plagiocephaly_level(ix.cvai);
  m.cephalic_index = ix.cephalic_index;
  if (std::isfinite(ix.cephalic_index)) m.cephalic_index_class = cephalic_index_class(ix.cephalic_index);
  const double hc_cm = ix.head_circumference_mm / 10.0;
  if (std::isfinite(hc_cm)) {
    m.head_circumference_who = place_on_standard(hc_cm, age_months, sex, builtin_who_head_circumference());
  } else {
    m.head_circumference_who.reason = "no head circumference (see the indices' reasons)";
  }
  return m;
}

nlohmann::json standard_measures_json(const StandardMeasures& m) {
  nlohmann::json j = {{"cvai_percent", pipeline_detail::finite_or_null(m.cvai_percent)},
                      {"cva_mm", pipeline_detail::finite_or_null(m.cva_mm)},
                      {"choa_level", m.choa_level > 0 ? nlohmann::json(m.choa_level) : nlohmann::json()},
                      {"choa_scale",
                       "Children's Healthcare of Atlanta plagiocephaly severity: 1 < 3.5 <= 2 < 6.25 <= 3 < 8.75 <= 4 "
                       "<= 11 < 5 (CVAI %)"},
                      {"cephalic_index", pipeline_detail::finite_or_null(m.cephalic_index)},
                      {"cephalic_index_class", m.cephalic_index_class},
                      {"cephalic_index_classes",
                       "dolichocephalic < 76 <= mesocephalic < 81 <= brachycephalic < 85.5 <= "
                       "hyperbrachycephalic"}};
  const StandardPlacement& hc = m.head_circumference_who;
  nlohmann::json w = {{"standard", "WHO Child Growth Standards, head circumference-for-age (2007), LMS by month"},
                      {"placed", hc.placed}};
  if (hc.placed)
    w.update({{"value_cm", hc.value},
              {"age_months", hc.age_months},
              {"sex", hc.sex},
              {"L", hc.L},
              {"M_cm", hc.M},
              {"S", hc.S},
              {"z", hc.z},
              {"percentile", hc.percentile},
              {"flag", hc.flag}});
  else
    w["reason"] = hc.reason;
  j["head_circumference_who"] = w;
  return j;
}

std::string standard_measures_text(const StandardMeasures& m) {
  char line[512];
  std::string out;
  if (m.choa_level > 0) {
    std::snprintf(line, sizeof line, "CVAI %.1f %% (CHOA %s), CVA %.1f mm", m.cvai_percent,
                  choa_level_text(m.choa_level).c_str(), m.cva_mm);
    out += line;
  }
  if (!m.cephalic_index_class.empty()) {
    std::snprintf(line, sizeof line, "%sCI %.1f (%s)", out.empty() ? "" : "; ", m.cephalic_index,
                  m.cephalic_index_class.c_str());
    out += line;
  }
  const StandardPlacement& hc = m.head_circumference_who;
  if (hc.placed) {
    std::snprintf(line, sizeof line, "%sHC %.1f cm: WHO z %+.2f, P%.0f%s%s", out.empty() ? "" : "; ", hc.value, hc.z,
                  hc.percentile, hc.flag.empty() ? "" : ", ", hc.flag.c_str());
    out += line;
  } else {
    out += (out.empty() ? "" : "; ") + std::string("HC not on the WHO standard: ") + hc.reason;
  }
  return out;
}

}  // namespace cranio
