#include "pacs_commitment.h"

#include <cranio/core/dicom_uid.h>
#include <cranio/core/error.h>

#include <condition_variable>
#include <cstring>
#include <mutex>

#include "pacs_internal.h"
// DCMTK: osconfig.h first (pacs_internal.h).
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmnet/scp.h>

namespace cranio::segmentation_detail {
namespace {

constexpr const char* kCommitmentSopInstance = "1.2.840.10008.1.20.1.1";  // the well-known instance

// Answers the PACS's N-EVENT-REPORT for one transaction and stops.
class CommitmentScp : public DcmSCP {
 public:
  explicit CommitmentScp(std::string transaction) : transaction_(std::move(transaction)) {}
  std::atomic<bool> stop{false};
  std::mutex m;
  std::condition_variable cv;
  bool answered = false;
  int committed = 0, failed = 0;

 protected:
  OFBool stopAfterConnectionTimeout() override { return stop.load(); }
  OFBool stopAfterCurrentAssociation() override { return stop.load(); }
  OFCondition handleIncomingCommand(T_DIMSE_Message* msg, const DcmPresentationContextInfo& info) override {
    if (msg->CommandField != DIMSE_N_EVENT_REPORT_RQ) return DcmSCP::handleIncomingCommand(msg, info);
    const T_DIMSE_N_EventReportRQ& rq = msg->msg.NEventReportRQ;
    T_ASC_PresentationContextID id = info.presentationContextID;
    DcmDataset* data = nullptr;
    if (rq.DataSetType != DIMSE_DATASET_NULL) {
      const OFCondition c = receiveDIMSEDataset(&id, &data);
      if (c.bad()) return c;
    }
    record(data);
    delete data;
    T_DIMSE_Message rsp;
    std::memset(&rsp, 0, sizeof rsp);
    rsp.CommandField = DIMSE_N_EVENT_REPORT_RSP;
    T_DIMSE_N_EventReportRSP& r = rsp.msg.NEventReportRSP;
    r.MessageIDBeingRespondedTo = rq.MessageID;
    r.DimseStatus = STATUS_Success;
    r.DataSetType = DIMSE_DATASET_NULL;
    r.EventTypeID = rq.EventTypeID;
    r.opts = O_NEVENTREPORT_AFFECTEDSOPCLASSUID | O_NEVENTREPORT_AFFECTEDSOPINSTANCEUID | O_NEVENTREPORT_EVENTTYPEID;
    OFStandard::strlcpy(r.AffectedSOPClassUID, rq.AffectedSOPClassUID, sizeof r.AffectedSOPClassUID);
    OFStandard::strlcpy(r.AffectedSOPInstanceUID, rq.AffectedSOPInstanceUID, sizeof r.AffectedSOPInstanceUID);
    return sendDIMSEMessage(id, &rsp, nullptr);
  }

 private:
  static int items(DcmItem& ds, const DcmTagKey& tag) {
    DcmSequenceOfItems* seq = nullptr;
    return ds.findAndGetSequence(tag, seq).good() && seq != nullptr ? static_cast<int>(seq->card()) : 0;
  }
  void record(DcmDataset* data) {
    OFString transaction;
    if (data != nullptr) data->findAndGetOFString(DCM_TransactionUID, transaction);
    if (data == nullptr || transaction != transaction_.c_str()) return;  // another transaction's answer
    std::lock_guard<std::mutex> lock(m);
    committed = items(*data, DCM_ReferencedSOPSequence);
    failed = items(*data, DCM_FailedSOPSequence);
    answered = true;
    stop = true;
    cv.notify_all();
  }
  std::string transaction_;
};

DcmDataset action_dataset(const std::string& transaction,
                          const std::vector<std::pair<std::string, std::string>>& refs) {
  DcmDataset ds;
  ds.putAndInsertString(DCM_TransactionUID, transaction.c_str());
  for (std::size_t i = 0; i < refs.size(); ++i) {
    DcmItem* item = nullptr;
    if (ds.findOrCreateSequenceItem(DCM_ReferencedSOPSequence, item, -2).good() && item != nullptr) {
      item->putAndInsertString(DCM_ReferencedSOPClassUID, refs[i].first.c_str());
      item->putAndInsertString(DCM_ReferencedSOPInstanceUID, refs[i].second.c_str());
    }
  }
  return ds;
}

}  // namespace

void request_commitment(const PacsNode& n, const std::vector<std::pair<std::string, std::string>>& refs, int port,
                        double wait_s, const PacsOptions& o, PacsStoreResult& out) {
  const std::string transaction = new_dicom_uid();
  TlsLayer listener_tls;  // before scp: it outlives the listener
  listener_tls.set_up(o, true);
  CommitmentScp scp(transaction);
  if (listener_tls) scp.getConfig().setTransportLayer(listener_tls.get());
  scp.setPort(static_cast<Uint16>(port));
  scp.setAETitle(o.calling_ae.c_str());
  scp.setConnectionBlockingMode(DUL_NOBLOCK);
  scp.setConnectionTimeout(1);
  scp.setACSETimeout(static_cast<Uint32>(o.timeout_s));
  scp.setDIMSETimeout(static_cast<Uint32>(o.timeout_s));
  scp.setHostLookupEnabled(OFFalse);
  // The PACS is the SCU of the report's association: the SCP role is ours.
  if (scp.addPresentationContext(UID_StorageCommitmentPushModelSOPClass, offered_transfer_syntaxes(), ASC_SC_ROLE_SCP)
          .bad() &&
      scp.addPresentationContext(UID_StorageCommitmentPushModelSOPClass, offered_transfer_syntaxes()).bad())
    throw InputError("cannot set up cranio's storage commitment listener", where(n));
  std::atomic<bool> listen_failed{false};
  std::thread listener([&] { listen_failed = scp.listen().bad(); });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  auto finish = [&] {
    scp.stop = true;
    listener.join();
  };
  if (listen_failed) {
    finish();
    throw InputError("cannot listen on port " + std::to_string(port) + " for the storage commitment", where(n),
                     "choose a free --commit-port, one the PACS has as cranio's address");
  }
  try {
    TlsLayer tls;
    Scu scu;
    connect(scu, tls, n, o, {{UID_StorageCommitmentPushModelSOPClass, ASC_SC_ROLE_DEFAULT}});
    const T_ASC_PresentationContextID id = scu.findPresentationContextID(UID_StorageCommitmentPushModelSOPClass, "");
    if (id == 0) {
      scu.releaseAssociation();
      out.commitment = "not offered";
      finish();
      return;
    }
    DcmDataset ds = action_dataset(transaction, refs);
    Uint16 status = 0;
    const OFCondition c = scu.sendACTIONRequest(id, kCommitmentSopInstance, 1, &ds, status);
    scu.releaseAssociation();
    if (c.bad() || status != STATUS_Success) {
      out.commitment = "refused: " + std::string(c.bad() ? c.text() : "status " + std::to_string(status));
      finish();
      return;
    }
  } catch (const InputError& e) {
    out.commitment = "refused: " + e.problem();
    finish();
    return;
  }
  {
    std::unique_lock<std::mutex> lock(scp.m);
    scp.cv.wait_for(lock, std::chrono::duration<double>(wait_s), [&] { return scp.answered; });
  }
  finish();
  if (!scp.answered) {
    out.commitment = "no answer";
  } else if (scp.failed > 0) {
    out.commitment = "refused: " + std::to_string(scp.failed) + " instances not committed";
    out.committed = scp.committed;
  } else {
    out.commitment = "committed";
    out.committed = scp.committed;
  }
}

}  // namespace cranio::segmentation_detail
