// The DICOM modules the results objects share (Patient, General Study,
// series, General Equipment, SOP Common). DCMTK stays inside report/src.
#pragma once

#include <cranio/dicom_results.h>

#include <string>

// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

namespace cranio::report_detail {

// The clock at writing, as DICOM DA and TM.
struct DicomNow {
  std::string date, time;
};
DicomNow dicom_now();

// Sets a string element; throws ComputationError naming the element.
void put(DcmItem& item, const DcmTagKey& tag, const std::string& value);
// One code sequence item (CodeValue, CodingSchemeDesignator, CodeMeaning).
void put_code(DcmItem& item, const DcmTagKey& sequence, const SrCode& code);

struct SeriesIds {
  std::string series_uid;
  int series_number = 0;
  std::string series_description;
};
// A results object of `kind` in `series`, with a new SOP instance UID.
DicomObject new_object(const std::string& kind, const std::string& sop_class, const std::filesystem::path& file,
                       const SeriesIds& series, const DicomOutputOptions& o);
// The modules every results object carries: Patient and General Study (the
// patient's), its series, General Equipment and SOP Common.
void put_common_modules(DcmItem& ds, const DicomResultsInput& in, const SeriesIds& series, const std::string& modality,
                        const DicomObject& object, const DicomOutputOptions& o, const DicomNow& now);

// Saves atomically (temporary file, then rename) as Explicit VR Little
// Endian with a meta header.
void save_dicom(DcmFileFormat& file, const std::filesystem::path& target);

// The Encapsulated PDF and the Comprehensive SR.
DicomObject write_encapsulated_pdf(const DicomResultsInput& in, const SeriesIds& series, const DicomOutputOptions& o,
                                   const DicomNow& now);
DicomObject write_measurement_report(const DicomResultsInput& in, const SeriesIds& series, const DicomOutputOptions& o,
                                     const DicomNow& now);

}  // namespace cranio::report_detail
