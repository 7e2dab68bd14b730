// The PACS client: C-FIND (Study Root, study/series/image level), C-GET and
// C-MOVE through DcmSCU, with retries and back-off around every
// association. Received files are named I0000001, ... (never by UID).
#include <cranio/core/error.h>
#include <cranio/pacs.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <thread>

#include "dcmtk_setup.h"
#include "dicom_header.h"
#include "pacs_internal.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmnet/scu.h>

namespace cranio {
namespace segmentation_detail {

OFList<OFString> offered_transfer_syntaxes() {
  OFList<OFString> xfers;
  for (const char* uid :
       {UID_LittleEndianExplicitTransferSyntax, UID_LittleEndianImplicitTransferSyntax,
        UID_JPEGProcess14SV1TransferSyntax, UID_JPEGLSLosslessTransferSyntax, UID_RLELosslessTransferSyntax})
    xfers.push_back(uid);
  return xfers;
}

const std::vector<const char*>& retrieved_storage_classes() {
  static const std::vector<const char*> classes{UID_CTImageStorage,
                                                UID_EnhancedCTImageStorage,
                                                UID_MRImageStorage,
                                                UID_SecondaryCaptureImageStorage,
                                                UID_XRayRadiationDoseSRStorage,
                                                UID_EncapsulatedPDFStorage,
                                                UID_ComprehensiveSRStorage};
  return classes;
}

}  // namespace segmentation_detail

namespace segmentation_detail {

ErrorContext where(const PacsNode& n) {
  return ErrorContext(n.called_ae + "@" + n.host + ":" + std::to_string(n.port), "", "", "pacs");
}

void connect(Scu& scu, TlsLayer& tls, const PacsNode& n, const PacsOptions& o,
             const std::vector<std::pair<const char*, T_ASC_SC_ROLE>>& contexts) {
  scu.setAETitle(o.calling_ae.c_str());
  scu.setPeerHostName(n.host.c_str());
  scu.setPeerPort(static_cast<Uint16>(n.port));
  scu.setPeerAETitle(n.called_ae.c_str());
  scu.setMaxReceivePDULength(static_cast<Uint32>(o.max_pdu));
  scu.setACSETimeout(static_cast<Uint32>(o.timeout_s));
  scu.setDIMSETimeout(static_cast<Uint32>(o.timeout_s));
  scu.setDIMSEBlockingMode(DIMSE_NONBLOCKING);
  scu.setConnectionTimeout(o.timeout_s);
  for (const auto& [uid, role] : contexts) scu.addPresentationContext(uid, offered_transfer_syntaxes(), role);
  OFCondition c = scu.initNetwork();
  if (c.good() && o.tls) {
    tls.set_up(o, false);
    c = scu.useSecureConnection(tls.get());
  }
  if (c.good()) c = scu.negotiateAssociation();
  if (c.bad() && o.tls)
    throw InputError(std::string("no DICOM TLS association with the PACS (") + c.text() + ")", where(n),
                     tls_failure_hint(c.text()));
  if (c.bad())
    throw InputError(std::string("no association with the PACS (") + c.text() + ")", where(n),
                     "check --host, --port and --called-ae, that the PACS knows cranio's AE title, and whether "
                     "it requires DICOM TLS ([pacs] tls)");
}

T_ASC_PresentationContextID context_for(DcmSCU& scu, const char* uid, const PacsNode& n) {
  const T_ASC_PresentationContextID id = scu.findPresentationContextID(uid, "");
  if (id == 0)
    throw InputError(std::string("the PACS refused the service ") + dcmFindNameOfUID(uid, uid), where(n),
                     "the PACS must allow cranio's AE title this query or retrieval");
  return id;
}

// One C-FIND; returns the matches (each dataset owned by the caller).
std::vector<std::unique_ptr<DcmDataset>> find(const PacsNode& n, const PacsOptions& o, DcmDataset& keys) {
  return with_retries(o, n, "C-FIND", [&](int) {
    TlsLayer tls;
    Scu scu;
    connect(scu, tls, n, o, {{UID_FINDStudyRootQueryRetrieveInformationModel, ASC_SC_ROLE_DEFAULT}});
    OFList<QRResponse*> responses;
    const OFCondition c =
        scu.sendFINDRequest(context_for(scu, UID_FINDStudyRootQueryRetrieveInformationModel, n), &keys, &responses);
    std::vector<std::unique_ptr<DcmDataset>> out;
    Uint16 final_status = 0xFFFF;
    for (QRResponse* r : responses) {
      if (r->m_dataset != nullptr && DICOM_PENDING_STATUS(r->m_status)) out.emplace_back(new DcmDataset(*r->m_dataset));
      if (!DICOM_PENDING_STATUS(r->m_status)) final_status = r->m_status;
      delete r;
    }
    scu.releaseAssociation();
    if (c.bad()) throw InputError(std::string("C-FIND failed (") + c.text() + ")", where(n));
    if (final_status != STATUS_Success)
      throw InputError("the PACS answered C-FIND with status " + std::to_string(final_status), where(n));
    return out;
  });
}

}  // namespace segmentation_detail

namespace {

using segmentation_detail::connect;
using segmentation_detail::context_for;
using segmentation_detail::find;
using segmentation_detail::where;
using segmentation_detail::with_retries;

// DcmSCU that writes received instances as I0000001, I0000002, ... in one
// folder; a C-GET's instances that were not asked for are refused.
class SpoolScu : public segmentation_detail::Scu {
 public:
  explicit SpoolScu(RetrieveRequest rq = {}) : rq_(std::move(rq)), folder_(rq_.folder) {}
  int written = 0, refused = 0;

 protected:
  OFCondition handleSTORERequest(const T_ASC_PresentationContextID id, DcmDataset* ds, OFBool& go_on,
                                 Uint16& status) override {
    if (ds != nullptr && !segmentation_detail::requested_instance(rq_, *ds)) {
      delete ds;  // owned here, as the base class would
      ++refused;
      go_on = OFTrue;
      status = STATUS_STORE_Refused_NotAuthorized;
      return EC_Normal;
    }
    return DcmSCU::handleSTORERequest(id, ds, go_on, status);
  }
  OFString createStorageFilename(DcmDataset*) override {
    char name[16];
    std::snprintf(name, sizeof name, "I%07d", ++written);
    return (std::filesystem::path(folder_) / name).string().c_str();
  }

 private:
  RetrieveRequest rq_;
  std::string folder_;
};

int number(DcmItem& ds, const DcmTagKey& tag) {
  const std::string s = segmentation_detail::get_string(ds, tag);
  return s.empty() ? 0 : std::atoi(s.c_str());
}

bool age_in_range(double age, const PacsQuery& q) {
  if (std::isnan(q.age_from_months) && std::isnan(q.age_to_months)) return true;
  if (std::isnan(age)) return false;
  return !(age < q.age_from_months) && !(age > q.age_to_months);
}

std::vector<PacsSeries> find_series(const PacsNode& n, const PacsOptions& o, const std::string& study_uid) {
  DcmDataset keys;
  keys.putAndInsertString(DCM_QueryRetrieveLevel, "SERIES");
  keys.putAndInsertString(DCM_StudyInstanceUID, study_uid.c_str());
  for (const DcmTagKey& t : {DCM_SeriesInstanceUID, DCM_Modality, DCM_SeriesNumber, DCM_NumberOfSeriesRelatedInstances})
    keys.insertEmptyElement(t);
  std::vector<PacsSeries> out;
  for (const auto& ds : find(n, o, keys))
    out.push_back({segmentation_detail::get_string(*ds, DCM_SeriesInstanceUID),
                   segmentation_detail::get_string(*ds, DCM_Modality), number(*ds, DCM_SeriesNumber),
                   number(*ds, DCM_NumberOfSeriesRelatedInstances)});
  std::sort(out.begin(), out.end(), [](const PacsSeries& a, const PacsSeries& b) {
    return a.series_number != b.series_number ? a.series_number < b.series_number : a.series_uid < b.series_uid;
  });
  return out;
}

}  // namespace

std::vector<PacsStudy> pacs_find(const PacsNode& n, const PacsQuery& q, const PacsOptions& o) {
  segmentation_detail::ensure_dcmtk_ready();
  DcmDataset keys;
  keys.putAndInsertString(DCM_QueryRetrieveLevel, "STUDY");
  keys.putAndInsertString(DCM_StudyDate, q.study_date.c_str());
  keys.putAndInsertString(DCM_ModalitiesInStudy, q.modality.c_str());
  for (const DcmTagKey& t : {DCM_StudyInstanceUID, DCM_PatientAge, DCM_PatientBirthDate, DCM_PatientSex})
    keys.insertEmptyElement(t);
  std::vector<PacsStudy> out;
  for (const auto& ds : find(n, o, keys)) {
    PacsStudy s;
    s.study_uid = segmentation_detail::get_string(*ds, DCM_StudyInstanceUID);
    s.study_date = segmentation_detail::get_string(*ds, DCM_StudyDate);
    s.demographics = segmentation_detail::read_demographics(*ds);
    if (s.study_uid.empty() || !age_in_range(s.demographics.age_months, q)) continue;
    s.series = find_series(n, o, s.study_uid);
    out.push_back(std::move(s));
  }
  std::sort(out.begin(), out.end(), [](const PacsStudy& a, const PacsStudy& b) { return a.study_uid < b.study_uid; });
  return out;
}

std::vector<std::string> pacs_find_instances(const PacsNode& n, const std::string& study_uid,
                                             const std::string& series_uid, const PacsOptions& o) {
  segmentation_detail::ensure_dcmtk_ready();
  DcmDataset keys;
  keys.putAndInsertString(DCM_QueryRetrieveLevel, "IMAGE");
  keys.putAndInsertString(DCM_StudyInstanceUID, study_uid.c_str());
  keys.putAndInsertString(DCM_SeriesInstanceUID, series_uid.c_str());
  keys.insertEmptyElement(DCM_SOPInstanceUID);
  std::vector<std::string> out;
  for (const auto& ds : find(n, o, keys)) out.push_back(segmentation_detail::get_string(*ds, DCM_SOPInstanceUID));
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

DcmDataset retrieve_keys(const RetrieveRequest& rq) {
  DcmDataset keys;
  keys.putAndInsertString(DCM_QueryRetrieveLevel, rq.sop_instance_uid.empty() ? "SERIES" : "IMAGE");
  keys.putAndInsertString(DCM_StudyInstanceUID, rq.study_uid.c_str());
  keys.putAndInsertString(DCM_SeriesInstanceUID, rq.series_uid.c_str());
  if (!rq.sop_instance_uid.empty()) keys.putAndInsertString(DCM_SOPInstanceUID, rq.sop_instance_uid.c_str());
  return keys;
}

// The final response's sub-operation counts, checked against what arrived.
void check_responses(OFList<RetrieveResponse*>& responses, const OFCondition& c, int files, const PacsNode& n,
                     RetrieveResult& out) {
  Uint16 final_status = 0xFFFF;
  for (RetrieveResponse* r : responses) {
    if (!DICOM_PENDING_STATUS(r->m_status)) {
      final_status = r->m_status;
      out.completed = static_cast<int>(r->m_numberOfCompletedSubops);
      out.failed = static_cast<int>(r->m_numberOfFailedSubops);
    }
    delete r;
  }
  responses.clear();
  if (c.bad()) throw InputError(std::string("the transfer broke off (") + c.text() + ")", where(n));
  if (final_status != STATUS_Success || out.failed > 0)
    throw InputError("the PACS reported status " + std::to_string(final_status) + " with " +
                         std::to_string(out.failed) + " failed sub-operations",
                     where(n));
  if (files < out.completed)
    throw InputError(std::to_string(files) + " of " + std::to_string(out.completed) + " instances arrived", where(n));
}

RetrieveResult get_once(const PacsNode& n, const RetrieveRequest& rq, const PacsOptions& o) {
  segmentation_detail::TlsLayer tls;
  SpoolScu scu(rq);
  std::vector<std::pair<const char*, T_ASC_SC_ROLE>> contexts{
      {UID_GETStudyRootQueryRetrieveInformationModel, ASC_SC_ROLE_DEFAULT}};
  for (const char* uid : segmentation_detail::retrieved_storage_classes()) contexts.push_back({uid, ASC_SC_ROLE_SCP});
  connect(scu, tls, n, o, contexts);
  scu.setStorageMode(DCMSCU_STORAGE_DISK);
  scu.setStorageDir(rq.folder.c_str());
  DcmDataset keys = retrieve_keys(rq);
  OFList<RetrieveResponse*> responses;
  const OFCondition c =
      scu.sendCGETRequest(context_for(scu, UID_GETStudyRootQueryRetrieveInformationModel, n), &keys, &responses);
  scu.releaseAssociation();
  RetrieveResult out;
  out.files = scu.written;
  out.refused_instances = scu.refused;
  check_responses(responses, c, out.files, n, out);
  return out;
}

RetrieveResult move_once(const PacsNode& n, const RetrieveRequest& rq, const PacsOptions& o) {
  const std::string ae = rq.move_ae.empty() ? o.calling_ae : rq.move_ae;
  segmentation_detail::StorageListener listener(rq, ae, n.called_ae, o);
  segmentation_detail::TlsLayer tls;
  segmentation_detail::Scu scu;
  connect(scu, tls, n, o, {{UID_MOVEStudyRootQueryRetrieveInformationModel, ASC_SC_ROLE_DEFAULT}});
  DcmDataset keys = retrieve_keys(rq);
  OFList<RetrieveResponse*> responses;
  const OFCondition c = scu.sendMOVERequest(context_for(scu, UID_MOVEStudyRootQueryRetrieveInformationModel, n),
                                            ae.c_str(), &keys, &responses);
  scu.releaseAssociation();
  RetrieveResult out;
  out.files = listener.finish();
  out.refused_instances = listener.refused_instances();
  out.refused_associations = listener.refused_associations();
  check_responses(responses, c, out.files, n, out);
  return out;
}

}  // namespace

RetrieveResult pacs_retrieve(const PacsNode& n, const RetrieveRequest& rq, const PacsOptions& o) {
  segmentation_detail::ensure_dcmtk_ready();
  namespace fs = std::filesystem;
  if (rq.method == RetrieveMethod::Move && rq.move_port <= 0)
    throw InputError("C-MOVE needs the port of cranio's storage SCP", where(n), "pass --move-port PORT");
  return with_retries(o, n, rq.method == RetrieveMethod::Get ? "C-GET" : "C-MOVE", [&](int attempt) {
    // Every attempt starts from an empty folder: no file of a broken
    // transfer is mixed into the next.
    std::error_code ec;
    fs::remove_all(rq.folder, ec);
    fs::create_directories(rq.folder, ec);
    if (ec) throw InputError("cannot create the spool folder (" + ec.message() + ")", ErrorContext(rq.folder));
    RetrieveResult r = rq.method == RetrieveMethod::Get ? get_once(n, rq, o) : move_once(n, rq, o);
    r.attempts = attempt;
    return r;
  });
}

}  // namespace cranio
