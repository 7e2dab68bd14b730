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

// The patient and study attributes exactly as found, so that the PACS files
// the object into that patient's study.
void put_patient_and_study(DcmItem& ds, const PatientStudy& p);

struct SeriesIds {
  std::string series_uid;
  int series_number = 0;
  std::string series_description;
};
// Series, General Equipment and SOP Common attributes.
void put_series_equipment_and_sop(DcmItem& ds, const SeriesIds& series, const std::string& modality,
                                  const std::string& sop_class, const std::string& sop_instance,
                                  const DicomOutputOptions& o, const std::string& software_version,
                                  const DicomNow& now);

// Saves atomically (temporary file, then rename) as Explicit VR Little
// Endian with a meta header.
void save_dicom(DcmFileFormat& file, const std::filesystem::path& target);

// The Encapsulated PDF and the Comprehensive SR.
DicomObject write_encapsulated_pdf(const DicomResultsInput& in, const SeriesIds& series, const DicomOutputOptions& o,
                                   const DicomNow& now);
DicomObject write_measurement_report(const DicomResultsInput& in, const SeriesIds& series, const DicomOutputOptions& o,
                                     const DicomNow& now);

}  // namespace cranio::report_detail
