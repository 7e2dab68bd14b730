// Results into the PACS: the study a comparison joins (C-FIND by accession
// number or patient ID), and C-STORE of the results series with a check by
// C-FIND that every instance arrived (docs/dicom.md, "Sending to the PACS").
#include <cranio/core/error.h>
#include <cranio/pacs.h>

#include <map>
#include <set>

#include "dcmtk_setup.h"
#include "dicom_header.h"
#include "pacs_commitment.h"
#include "pacs_internal.h"
// DCMTK: osconfig.h first (pacs_internal.h).
#include <dcmtk/dcmdata/dctk.h>

namespace cranio {
namespace {

using segmentation_detail::get_string;

struct Instance {
  std::string file, study_uid, series_uid, sop_class, sop_instance;
};

Instance read_instance(const std::string& file) {
  DcmFileFormat ff;
  const OFCondition st = ff.loadFile(OFFilename(file.c_str()), EXS_Unknown, EGL_noChange, 256, ERM_fileOnly);
  if (st.bad())
    throw InputError(std::string("not a DICOM file (") + st.text() + ")", ErrorContext(file),
                     "give the folder that --dicom-out wrote");
  DcmDataset& ds = *ff.getDataset();
  Instance in{file, get_string(ds, DCM_StudyInstanceUID), get_string(ds, DCM_SeriesInstanceUID),
              get_string(ds, DCM_SOPClassUID), get_string(ds, DCM_SOPInstanceUID)};
  if (in.study_uid.empty() || in.series_uid.empty() || in.sop_class.empty() || in.sop_instance.empty())
    throw InputError("the file lacks its study, series or SOP instance UID", ErrorContext(file));
  return in;
}

// The instances of the files' series the PACS holds now.
std::set<std::string> held(const PacsNode& n, const std::vector<Instance>& instances, const PacsOptions& o) {
  std::set<std::pair<std::string, std::string>> series;
  for (const Instance& i : instances) series.insert({i.study_uid, i.series_uid});
  std::set<std::string> out;
  for (const auto& [study, s] : series)
    for (const std::string& uid : pacs_find_instances(n, study, s, o)) out.insert(uid);
  return out;
}

// One association: every instance not yet held, by C-STORE.
void store_once(const PacsNode& n, const std::vector<const Instance*>& todo, const PacsOptions& o) {
  std::set<std::string> classes;
  for (const Instance* i : todo) classes.insert(i->sop_class);
  std::vector<std::pair<const char*, T_ASC_SC_ROLE>> contexts;
  for (const std::string& c : classes) contexts.push_back({c.c_str(), ASC_SC_ROLE_DEFAULT});
  segmentation_detail::TlsLayer tls;
  segmentation_detail::Scu scu;
  segmentation_detail::connect(scu, tls, n, o, contexts);
  for (const Instance* i : todo) {
    Uint16 status = 0;
    const OFCondition c = scu.sendSTORERequest(segmentation_detail::context_for(scu, i->sop_class.c_str(), n),
                                               OFFilename(i->file.c_str()), nullptr, status);
    if (c.bad() || (status != STATUS_Success && (status & 0xF000) != 0xB000)) {
      scu.abortAssociation();
      throw InputError("C-STORE failed (" + std::string(c.bad() ? c.text() : "status " + std::to_string(status)) + ")",
                       ErrorContext(i->file, "", "", "pacs"),
                       "check that the PACS accepts cranio's AE title and SR/PDF objects");
    }
  }
  scu.releaseAssociation();
}

}  // namespace

PacsStoreResult pacs_store(const PacsNode& n, const PacsStoreRequest& rq, const PacsOptions& o) {
  segmentation_detail::ensure_dcmtk_ready();
  if (rq.files.empty()) throw InputError("no DICOM files to send", segmentation_detail::where(n));
  std::vector<Instance> instances;
  for (const std::string& f : rq.files) instances.push_back(read_instance(f));
  PacsStoreResult out;
  out.instances = static_cast<int>(instances.size());
  const std::set<std::string> before = held(n, instances, o);
  segmentation_detail::with_retries(o, n, "C-STORE", [&](int attempt) {
    out.attempts = attempt;
    // After a broken association, what arrived is not sent again.
    const std::set<std::string> now = attempt == 1 ? before : held(n, instances, o);
    std::vector<const Instance*> todo;
    for (const Instance& i : instances)
      if (now.count(i.sop_instance) == 0) todo.push_back(&i);
    if (!todo.empty()) store_once(n, todo, o);
    return attempt;
  });
  for (const Instance& i : instances) out.already_there += static_cast<int>(before.count(i.sop_instance));
  out.sent = out.instances - out.already_there;  // the rest, over however many attempts
  const std::set<std::string> after = held(n, instances, o);
  for (const Instance& i : instances) {
    if (after.count(i.sop_instance) == 0)
      throw InputError("the PACS does not list an instance it was sent", ErrorContext(i.file, "", "", "pacs"),
                       "run `cranio pacs store` again; instances already there are not sent twice");
    ++out.verified;
  }
  if (rq.commit_port > 0) {
    std::vector<std::pair<std::string, std::string>> refs;
    for (const Instance& i : instances) refs.push_back({i.sop_class, i.sop_instance});
    segmentation_detail::request_commitment(n, refs, rq.commit_port, rq.commit_wait_s, o, out);
  }
  return out;
}

PatientStudy pacs_find_patient_study(const PacsNode& n, const StudyLookup& lookup, const PacsOptions& o) {
  segmentation_detail::ensure_dcmtk_ready();
  if (lookup.accession_number.empty() == lookup.patient_id.empty())
    throw InputError("name the study by exactly one of accession number and patient ID", segmentation_detail::where(n),
                     "pass --study ACCESSION or --patient-id ID");
  DcmDataset keys;
  keys.putAndInsertString(DCM_QueryRetrieveLevel, "STUDY");
  keys.putAndInsertString(DCM_AccessionNumber, lookup.accession_number.c_str());
  keys.putAndInsertString(DCM_PatientID, lookup.patient_id.c_str());
  for (const DcmTagKey& t : {DCM_SpecificCharacterSet, DCM_PatientName, DCM_IssuerOfPatientID, DCM_PatientBirthDate,
                             DCM_PatientSex, DCM_PatientAge, DCM_StudyInstanceUID, DCM_StudyDate, DCM_StudyTime,
                             DCM_StudyID, DCM_ReferringPhysicianName, DCM_StudyDescription})
    keys.insertEmptyElement(t);
  const auto matches = segmentation_detail::find(n, o, keys);
  const std::string by = lookup.accession_number.empty() ? "--patient-id" : "--study";
  if (matches.size() != 1)
    throw InputError(std::to_string(matches.size()) + " studies on the PACS match " + by,
                     ErrorContext("", "", by, "pacs"),
                     matches.empty() ? "check the accession number or patient ID"
                                     : "name the study by its accession number (--study)");
  PatientStudy p = segmentation_detail::read_patient_study(*matches.front(), by);
  if (p.study_uid.empty())
    throw InputError("the PACS answered without a StudyInstanceUID", segmentation_detail::where(n));
  p.source = "C-FIND";
  return p;
}

}  // namespace cranio
