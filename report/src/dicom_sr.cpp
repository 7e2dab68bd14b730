// The measures as a Comprehensive SR following TID 1500 (Measurement
// Report): one measurement group for scan a's head surface, one NUM per
// finding with its normality, severity, normal range, z-score, percentile
// and the reference it was placed on (docs/dicom.md, "Structured report").
#include <cranio/core/error.h>

#include <cmath>
#include <cstdio>

#include "dicom_modules.h"
// DCMTK: osconfig.h first (dicom_modules.h).
#include <dcmtk/dcmsr/codes/dcm.h>
#include <dcmtk/dcmsr/dsrdoc.h>

namespace cranio::report_detail {
namespace {

DSRCodedEntryValue coded(const SrCode& c) {
  return {c.value.c_str(), c.scheme.c_str(), c.meaning.c_str()};
}

const SrCode kNoUnits{"1", "UCUM", "no units"};
const SrCode kPercent{"%", "UCUM", "percent"};
const SrCode kNormal{"17621005", "SCT", "Normal"};
const SrCode kAbnormal{"263654008", "SCT", "Abnormal"};
const SrCode kSeverity{"246112005", "SCT", "Severity"};
const SrCode kSeverityClass{"CRANIO-R03", kCranioCodingScheme, "Severity class"};
const SrCode kLowerLimit{"CRANIO-R01", kCranioCodingScheme, "Normal range lower limit"};
const SrCode kUpperLimit{"CRANIO-R02", kCranioCodingScheme, "Normal range upper limit"};

// A DS value: at most 16 characters.
std::string ds(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.6g", std::abs(v) < 1e-12 ? 0.0 : v);
  return s;
}

// Builds the tree with the cursor on a parent: each add goes below it and
// returns there, except open(), which stays on the new container.
class Tree {
 public:
  explicit Tree(DSRDocumentTree& t) : t_(t) {}
  void open(DSRTypes::E_RelationshipType rel, const DSRCodedEntryValue& name) {
    check(t_.addChildContentItem(rel, DSRTypes::VT_Container, name), name);
    check(t_.getCurrentContentItem().setContinuityOfContent(DSRTypes::COC_Separate), name);
  }
  void close() { t_.goUp(); }
  void text(DSRTypes::E_RelationshipType rel, const DSRCodedEntryValue& name, const std::string& value) {
    if (value.empty()) return;
    check(t_.addChildContentItem(rel, DSRTypes::VT_Text, name), name);
    check(t_.getCurrentContentItem().setStringValue(value.c_str()), name);
    t_.goUp();
  }
  void uid(DSRTypes::E_RelationshipType rel, const DSRCodedEntryValue& name, const std::string& value) {
    check(t_.addChildContentItem(rel, DSRTypes::VT_UIDRef, name), name);
    check(t_.getCurrentContentItem().setStringValue(value.c_str()), name);
    t_.goUp();
  }
  void code(DSRTypes::E_RelationshipType rel, const DSRCodedEntryValue& name, const SrCode& value) {
    check(t_.addChildContentItem(rel, DSRTypes::VT_Code, name), name);
    check(t_.getCurrentContentItem().setCodeValue(coded(value)), name);
    t_.goUp();
  }
  // A NUM; stays on it when `stay` (its properties go below it). NaN: the
  // measurement-failure qualifier instead of a value.
  void num(DSRTypes::E_RelationshipType rel, const DSRCodedEntryValue& name, double value, const SrCode& unit,
           bool stay = false) {
    check(t_.addChildContentItem(rel, DSRTypes::VT_Num, name), name);
    const DSRNumericMeasurementValue v =
        std::isfinite(value) ? DSRNumericMeasurementValue(ds(value).c_str(), coded(unit))
                             : DSRNumericMeasurementValue(DSRCodedEntryValue("114006", "DCM", "Measurement failure"));
    check(t_.getCurrentContentItem().setNumericValue(v), name);
    if (!stay) t_.goUp();
  }
  void template_id(const char* id) { check(t_.getCurrentContentItem().setTemplateIdentification(id, "DCMR"), {}); }

 private:
  void check(const OFCondition& c, const DSRCodedEntryValue& name) const {
    if (c.bad())
      throw ComputationError(std::string("the SR refused a content item (") + c.text() + ")",
                             ErrorContext("", "", name.getCodeMeaning().c_str()));
  }
  void check(std::size_t node, const DSRCodedEntryValue& name) const {
    if (node == 0) check(SR_EC_CannotAddContentItem, name);
  }
  DSRDocumentTree& t_;
};

constexpr auto kContains = DSRTypes::RT_contains;
constexpr auto kProperties = DSRTypes::RT_hasProperties;
constexpr auto kContext = DSRTypes::RT_hasObsContext;
constexpr auto kModifier = DSRTypes::RT_hasConceptMod;

// TID 1500 rows 1-4: language, observer (the device) and the procedure.
void header(Tree& t, const DicomResultsInput& in, const std::string& device_uid) {
  t.code(kModifier, CODE_DCM_LanguageOfContentItemAndDescendants, {"eng", "RFC5646", "English"});
  t.code(kContext, CODE_DCM_ObserverType, {"121007", "DCM", "Device"});
  t.uid(kContext, CODE_DCM_DeviceObserverUID, device_uid);
  t.text(kContext, CODE_DCM_DeviceObserverName, "cranio");
  t.text(kContext, CODE_DCM_DeviceObserverManufacturer, "cranio");
  t.code(kModifier, CODE_DCM_ProcedureReported, in.procedure);
}

// One finding: TID 300 with TID 310/312's normality and normal range.
void measure(Tree& t, const SrMeasure& m) {
  t.num(kContains, coded(m.name), m.value, m.unit.value.empty() ? kNoUnits : m.unit, true);
  // Normal or abnormal only where a normal range exists to say so.
  if (std::isfinite(m.value) && (std::isfinite(m.normal_low) || std::isfinite(m.normal_high)))
    t.code(kProperties, CODE_DCM_Normality, m.outside_normal ? kAbnormal : kNormal);
  if (!m.severity.value.empty()) t.code(kProperties, coded(kSeverity), m.severity);
  t.text(kProperties, coded(kSeverityClass), m.severity_class);
  t.text(kProperties, CODE_DCM_NormalRangeDescription, m.normal_range);
  const SrCode& unit = m.unit.value.empty() ? kNoUnits : m.unit;
  if (std::isfinite(m.normal_low)) t.num(kProperties, coded(kLowerLimit), m.normal_low, unit);
  if (std::isfinite(m.normal_high)) t.num(kProperties, coded(kUpperLimit), m.normal_high, unit);
  if (std::isfinite(m.z)) t.num(kProperties, CODE_DCM_GrowthZScore, m.z, kNoUnits);
  if (std::isfinite(m.percentile)) t.num(kProperties, CODE_DCM_GrowthPercentileRank, m.percentile, kPercent);
  t.text(kProperties, CODE_DCM_ReferenceAuthority, m.reference);
  t.text(kProperties, CODE_DCM_Comment, m.sentence);
  t.close();
}

void put_coding_schemes(DSRDocument& doc) {
  DSRCodingSchemeIdentificationList& list = doc.getCodingSchemeIdentification();
  if (list.addItem(kCranioCodingScheme).good()) {
    list.setCodingSchemeName("cranio head shape measures");
    list.setCodingSchemeResponsibleOrganization("cranio (docs/dicom.md)");
  }
}

}  // namespace

DicomObject write_measurement_report(const DicomResultsInput& in, const SeriesIds& series, const DicomOutputOptions& o,
                                     const DicomNow& now) {
  DSRDocument doc(DSRTypes::DT_ComprehensiveSR);
  doc.setSpecificCharacterSetType(DSRTypes::CS_UTF8);
  doc.setManufacturer("cranio");
  DSRDocumentTree& tree = doc.getTree();
  if (tree.addContentItem(DSRTypes::RT_isRoot, DSRTypes::VT_Container) == 0 ||
      tree.getCurrentContentItem().setConceptName(CODE_DCM_ImagingMeasurementReport).bad())
    throw ComputationError("cannot start the structured report");
  Tree t(tree);
  t.template_id("1500");
  header(t, in, new_dicom_uid(o.uid_root));
  t.open(kContains, CODE_DCM_ImagingMeasurements);
  t.open(kContains, CODE_DCM_MeasurementGroup);
  t.template_id("1501");
  t.text(kContext, CODE_DCM_TrackingIdentifier, "head surface (scan a)");
  t.uid(kContext, CODE_DCM_TrackingUniqueIdentifier, new_dicom_uid(o.uid_root));
  for (const SrMeasure& m : in.measures) measure(t, m);
  t.close();
  t.close();
  put_coding_schemes(doc);
  doc.completeDocument();

  const DicomObject out = new_object("sr", UID_ComprehensiveSRStorage, in.out_dir / "results_sr.dcm", series, o);
  DcmFileFormat file;
  DcmDataset& ds = *file.getDataset();
  if (doc.write(ds).bad()) throw ComputationError("cannot write the structured report");
  // DSRDocument made its own UIDs and dates: the patient's study and
  // cranio's series replace them.
  put_common_modules(ds, in, series, "SR", out, o, now);
  put(ds, DCM_ContentDate, now.date);
  put(ds, DCM_ContentTime, now.time);
  save_dicom(file, out.file);
  return out;
}

}  // namespace cranio::report_detail
