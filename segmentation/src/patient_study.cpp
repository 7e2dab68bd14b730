// The patient and study attributes the results' DICOM objects copy, from a
// file's header or a C-FIND answer. They identify the child and are held in
// memory only (cranio/core/patient_study.h).
#include <cranio/core/error.h>
#include <cranio/segmentation.h>

#include "dcmtk_setup.h"
#include "dicom_header.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

namespace cranio {
namespace segmentation_detail {

PatientStudy read_patient_study(DcmItem& ds, const std::string& where) {
  if (ds.tagExists(DCM_SpecificCharacterSet)) {
    const OFCondition c = ds.convertToUTF8();
    if (c.bad())
      throw InputError(std::string("cannot read the patient's name in its character set (") + c.text() + ")",
                       ErrorContext(where, "", "SpecificCharacterSet"));
  }
  PatientStudy p;
  p.patient_name = get_string(ds, DCM_PatientName);
  p.patient_id = get_string(ds, DCM_PatientID);
  p.issuer_of_patient_id = get_string(ds, DCM_IssuerOfPatientID);
  p.patient_birth_date = get_string(ds, DCM_PatientBirthDate);
  p.patient_sex = get_string(ds, DCM_PatientSex);
  p.patient_age = get_string(ds, DCM_PatientAge);
  p.study_uid = get_string(ds, DCM_StudyInstanceUID);
  p.study_date = get_string(ds, DCM_StudyDate);
  p.study_time = get_string(ds, DCM_StudyTime);
  p.study_id = get_string(ds, DCM_StudyID);
  p.accession_number = get_string(ds, DCM_AccessionNumber);
  p.referring_physician_name = get_string(ds, DCM_ReferringPhysicianName);
  p.study_description = get_string(ds, DCM_StudyDescription);
  return p;
}

}  // namespace segmentation_detail

PatientStudy read_patient_study(const std::string& dicom_file) {
  segmentation_detail::ensure_dcmtk_ready();
  DcmFileFormat ff;
  const OFCondition st = ff.loadFile(OFFilename(dicom_file.c_str()), EXS_Unknown, EGL_noChange, 4096);
  if (st.bad())
    throw InputError(std::string("not a readable DICOM file (") + st.text() + ")", ErrorContext(dicom_file));
  PatientStudy p = segmentation_detail::read_patient_study(*ff.getDataset(), dicom_file);
  if (p.study_uid.empty())
    throw InputError("the file has no StudyInstanceUID", ErrorContext(dicom_file, "", "StudyInstanceUID"));
  p.source = "CT header";
  return p;
}

}  // namespace cranio
