// The codes of the structured report: each finding's measure and unit, and
// its severity (docs/dicom.md, "Codes"; the test Dicom.EveryConceptIsCoded
// reads the table there back).
#include <cranio/core.h>
#include <cranio/pipeline.h>
#include <cranio/pipeline/results_dicom.h>

#include <cmath>
#include <map>

namespace cranio {
namespace {

SrCode cranio_code(const char* value, const char* meaning) {
  return {value, kCranioCodingScheme, meaning};
}

// The severity words of the findings' classes (CHOA levels, the atlas
// range) as SNOMED CT qualifiers; none for "within ..." and CHOA level 1.
SrCode severity_code(const std::string& severity) {
  if (severity.find("severe") != std::string::npos) return {"24484000", "SCT", "Severe"};
  if (severity.find("moderate") != std::string::npos) return {"6736007", "SCT", "Moderate"};
  if (severity.find("mild") != std::string::npos) return {"255604002", "SCT", "Mild"};
  return {};
}

// What a finding's range comes from, for Reference Authority: the
// published standard, or the atlas bin's members.
std::string reference_of(const Finding& f) {
  std::string r;
  if (std::isfinite(f.normal_low) || std::isfinite(f.normal_high)) {
    if (f.measure == "CVAI") r = "Children's Healthcare of Atlanta plagiocephaly severity scale";
    if (f.measure == "head circumference") r = "WHO Child Growth Standards, head circumference-for-age";
    if (f.measure == "cephalic index") r = "cephalic index reference curve ([compare.indices.reference])";
  }
  if (f.bin && f.bin->placed())
    r += (r.empty() ? "" : "; ") + std::string("atlas bin ") + f.bin->bin + " (" + std::to_string(f.bin->members) +
         " members)";
  return r;
}

}  // namespace

SrCode finding_code(const std::string& measure) {
  static const std::map<std::string, SrCode> kCodes{
      {"CVAI", cranio_code("CRANIO-M01", "Cranial vault asymmetry index")},
      {"cephalic index", cranio_code("CRANIO-M02", "Cephalic index")},
      {"head circumference", {"9843-4", "LN", "Head Occipital-frontal circumference"}},
      {"Posterior asymmetry PAS", cranio_code("CRANIO-M03", "Posterior asymmetry score")},
      {"Anterior asymmetry AS", cranio_code("CRANIO-M04", "Anterior asymmetry score")},
      {"volume above the measurement plane", cranio_code("CRANIO-M05", "Head volume above the measurement plane")},
      {"deviation from the atlas mean", cranio_code("CRANIO-M06", "Surface deviation from the atlas mean")},
      {"changed area DS(H)", cranio_code("CRANIO-M07", "Changed surface area fraction DS(H)")},
  };
  const auto it = kCodes.find(measure);
  if (it == kCodes.end())
    throw ComputationError("the finding \"" + measure + "\" has no code for the structured report",
                           ErrorContext("", "", "docs/dicom.md"));
  return it->second;
}

SrCode ucum_unit(const std::string& unit) {
  static const std::map<std::string, SrCode> kUnits{{"%", {"%", "UCUM", "percent"}},
                                                    {"cm", {"cm", "UCUM", "centimeter"}},
                                                    {"mm", {"mm", "UCUM", "millimeter"}},
                                                    {"mL", {"mL", "UCUM", "milliliter"}},
                                                    {"", {"1", "UCUM", "no units"}}};
  const auto it = kUnits.find(unit);
  if (it == kUnits.end())
    throw ComputationError("the unit \"" + unit + "\" has no UCUM code", ErrorContext("", "", "docs/dicom.md"));
  return it->second;
}

std::vector<SrMeasure> sr_measures(const std::vector<Finding>& findings) {
  std::vector<SrMeasure> out;
  for (const Finding& f : findings) {
    SrMeasure m;
    m.name = finding_code(f.measure);
    m.value = f.value;
    m.unit = ucum_unit(f.unit);
    m.normal_low = f.normal_low;
    m.normal_high = f.normal_high;
    m.normal_range = f.normal_range;
    m.z = f.z;
    m.percentile = f.percentile;
    m.severity = severity_code(f.severity);
    m.severity_class = f.severity;
    m.outside_normal = f.outside_normal;
    m.reference = reference_of(f);
    m.sentence = f.sentence;
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace cranio
