#include "dicom_modules.h"

#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>

#include <ctime>

namespace cranio::report_detail {

DicomNow dicom_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char date[16], time[16];
  std::strftime(date, sizeof date, "%Y%m%d", &tm);
  std::strftime(time, sizeof time, "%H%M%S", &tm);
  return {date, time};
}

void put(DcmItem& item, const DcmTagKey& tag, const std::string& value) {
  if (item.putAndInsertString(tag, value.c_str()).bad())
    throw ComputationError("cannot set a DICOM element", ErrorContext("", "", DcmTag(tag).getTagName()));
}

void put_code(DcmItem& item, const DcmTagKey& sequence, const SrCode& code) {
  DcmItem* entry = nullptr;
  if (item.findOrCreateSequenceItem(sequence, entry, -2).bad() || entry == nullptr)
    throw ComputationError("cannot set a DICOM element", ErrorContext("", "", DcmTag(sequence).getTagName()));
  put(*entry, DCM_CodeValue, code.value);
  put(*entry, DCM_CodingSchemeDesignator, code.scheme);
  put(*entry, DCM_CodeMeaning, code.meaning);
}

namespace {

// The patient and study attributes exactly as found, so that the PACS files
// the object into that patient's study.
void put_patient_and_study(DcmItem& ds, const PatientStudy& p) {
  put(ds, DCM_PatientName, p.patient_name);
  put(ds, DCM_PatientID, p.patient_id);
  if (!p.issuer_of_patient_id.empty()) put(ds, DCM_IssuerOfPatientID, p.issuer_of_patient_id);
  put(ds, DCM_PatientBirthDate, p.patient_birth_date);
  put(ds, DCM_PatientSex, p.patient_sex);
  if (!p.patient_age.empty()) put(ds, DCM_PatientAge, p.patient_age);
  put(ds, DCM_StudyInstanceUID, p.study_uid);
  put(ds, DCM_StudyDate, p.study_date);
  put(ds, DCM_StudyTime, p.study_time);
  put(ds, DCM_StudyID, p.study_id);
  put(ds, DCM_AccessionNumber, p.accession_number);
  put(ds, DCM_ReferringPhysicianName, p.referring_physician_name);
  if (!p.study_description.empty()) put(ds, DCM_StudyDescription, p.study_description);
}

}  // namespace

DicomObject new_object(const std::string& kind, const std::string& sop_class, const std::filesystem::path& file,
                       const SeriesIds& series, const DicomOutputOptions& o) {
  DicomObject out;
  out.kind = kind;
  out.sop_class_uid = sop_class;
  out.sop_instance_uid = new_dicom_uid(o.uid_root);
  out.file = file;
  out.series_uid = series.series_uid;
  out.series_number = series.series_number;
  return out;
}

void put_common_modules(DcmItem& ds, const DicomResultsInput& in, const SeriesIds& series, const std::string& modality,
                        const DicomObject& object, const DicomOutputOptions& o, const DicomNow& now) {
  put_patient_and_study(ds, in.patient);
  // UTF-8: names in the patient module may hold any script.
  put(ds, DCM_SpecificCharacterSet, "ISO_IR 192");
  put(ds, DCM_SOPClassUID, object.sop_class_uid);
  put(ds, DCM_SOPInstanceUID, object.sop_instance_uid);
  put(ds, DCM_InstanceCreationDate, now.date);
  put(ds, DCM_InstanceCreationTime, now.time);
  put(ds, DCM_Modality, modality);
  put(ds, DCM_SeriesInstanceUID, series.series_uid);
  put(ds, DCM_SeriesNumber, std::to_string(series.series_number));
  put(ds, DCM_SeriesDate, now.date);
  put(ds, DCM_SeriesTime, now.time);
  put(ds, DCM_SeriesDescription, series.series_description);
  put(ds, DCM_Manufacturer, "cranio");
  put(ds, DCM_ManufacturerModelName, "cranio");
  put(ds, DCM_SoftwareVersions, in.software_version);
  if (!o.institution_name.empty()) put(ds, DCM_InstitutionName, o.institution_name);
  put(ds, DCM_InstanceNumber, "1");
}

void save_dicom(DcmFileFormat& file, const std::filesystem::path& target) {
  write_atomically(target, [&](const std::filesystem::path& tmp) {
    const OFCondition st = file.saveFile(OFFilename(tmp.c_str()), EXS_LittleEndianExplicit);
    if (st.bad()) throw EnvironmentError(std::string("cannot write (") + st.text() + ")", ErrorContext(target));
  });
}

}  // namespace cranio::report_detail
