// The patient and the study a result belongs to, as the PACS records them.
// These fields identify the child: they are held in memory only, taken from
// the input CT's header or from the PACS (never typed in), and written only
// into the DICOM objects that go back into the patient's record
// (docs/dicom.md, docs/conventions.md "Identifying data").
#pragma once

#include <string>

namespace cranio {

struct PatientStudy {
  // Patient module
  std::string patient_name, patient_id, issuer_of_patient_id;
  std::string patient_birth_date;  // DICOM DA
  std::string patient_sex;         // M, F, O or empty
  std::string patient_age;         // DICOM AS, e.g. "005M"; may be empty
  // General study module
  std::string study_uid;  // StudyInstanceUID: the results join this study
  std::string study_date, study_time, study_id, accession_number, referring_physician_name, study_description;
  std::string source = "";  // how it was found: "CT header" or "C-FIND"; never a path or UID
  [[nodiscard]] bool empty() const { return study_uid.empty(); }
};

}  // namespace cranio
