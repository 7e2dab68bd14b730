// A comparison's results as DICOM objects for the patient's record
// (docs/dicom.md): the report as an Encapsulated PDF and the measures as a
// Comprehensive SR following TID 1500 (Measurement Report), each in a new
// series of the patient's study (a series holds one modality: DOC, SR). DCMTK (dcmdata, dcmsr) stays private.
#pragma once

#include <cranio/core/dicom_uid.h>
#include <cranio/core/patient_study.h>

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace cranio {

// Section [dicom.output].
struct DicomOutputOptions {
  // Root of the series and SOP instance UIDs cranio makes; empty: the
  // UUID-derived root 2.25 (ITU-T X.667), one random UUID per UID.
  std::string uid_root;
  int series_number = 9001;  // the PDF's series; the SR's is the next number
  std::string series_description = "cranio head shape";
  std::string institution_name;  // General Equipment; empty: absent
  template <class V>
  void visit(V& v) {
    v("uid_root", uid_root);
    v("series_number", series_number);
    v("series_description", series_description);
    v("institution_name", institution_name);
  }
};

// A coded concept: (code value, coding scheme designator, code meaning).
struct SrCode {
  std::string value, scheme, meaning;
};

// cranio's private coding scheme (docs/dicom.md, "Codes").
inline constexpr const char* kCranioCodingScheme = "99CRANIO";

// One finding as the SR holds it: a NUM with its unit, and beside it the
// normal range, z, percentile, severity and the reference it was placed on.
struct SrMeasure {
  SrCode name;  // the measure (concept name)
  double value = std::numeric_limits<double>::quiet_NaN();
  SrCode unit;  // UCUM
  double normal_low = std::numeric_limits<double>::quiet_NaN(), normal_high = std::numeric_limits<double>::quiet_NaN();
  std::string normal_range;  // as the report reads it
  double z = std::numeric_limits<double>::quiet_NaN();
  double percentile = std::numeric_limits<double>::quiet_NaN();
  SrCode severity;             // SNOMED CT mild / moderate / severe, or normal; empty value: none
  std::string severity_class;  // the class as the report names it ("moderate (CHOA level 3)")
  bool outside_normal = false;
  std::string reference;  // what it was placed on: "CHOA", "WHO", "atlas bin M_3-6m", ...
  std::string sentence;   // the report's sentence
};

struct DicomResultsInput {
  PatientStudy patient;       // required: study_uid at least
  std::filesystem::path pdf;  // report.pdf; empty: no Encapsulated PDF
  std::string title = "Head shape comparison";
  std::vector<SrMeasure> measures;
  SrCode procedure;               // TID 1500 "Procedure reported"
  std::string software_version;   // cranio's
  std::filesystem::path out_dir;  // created; files results_pdf.dcm, results_sr.dcm
};

struct DicomObject {
  std::filesystem::path file;
  std::string kind;  // "pdf", "sr"
  std::string sop_class_uid, sop_instance_uid, series_uid;
  int series_number = 0;
};

struct DicomResults {
  std::vector<DicomObject> objects;  // the PDF (when given), then the SR
};

// Writes the objects (each atomically). Throws InputError when the patient
// has no study, ComputationError when DCMTK refuses an element.
DicomResults write_dicom_results(const DicomResultsInput& input, const DicomOutputOptions& options = {});

}  // namespace cranio
