// cranio's storage SCP for C-MOVE: DcmStorageSCP on a thread, in
// non-blocking mode so that it can be stopped once the move is done.
#include <cranio/core/error.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "dicom_header.h"
#include "pacs_internal.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmnet/dstorscp.h>

namespace cranio::segmentation_detail {

bool requested_instance(const RetrieveRequest& rq, DcmItem& ds) {
  if (get_string(ds, DCM_StudyInstanceUID) != rq.study_uid || get_string(ds, DCM_SeriesInstanceUID) != rq.series_uid)
    return false;
  const std::string sop = get_string(ds, DCM_SOPInstanceUID);
  if (!rq.sop_instance_uid.empty()) return sop == rq.sop_instance_uid;
  return rq.sop_instance_uids.empty() ||
         std::binary_search(rq.sop_instance_uids.begin(), rq.sop_instance_uids.end(), sop);
}

// Another DICOM node may push to the port while a retrieval listens: only
// the PACS's associations are taken, and only the instances asked for.
class SpoolScp : public DcmStorageSCP {
 public:
  SpoolScp(RetrieveRequest rq, std::string peer_ae, std::string peer_host)
      : rq_(std::move(rq)), peer_ae_(std::move(peer_ae)), peer_host_(std::move(peer_host)) {}
  std::atomic<bool> stop{false};
  mutable std::atomic<int> stored{0};
  std::atomic<int> refused_instances{0}, refused_associations{0};

 protected:
  OFBool stopAfterConnectionTimeout() override { return stop.load(); }
  OFBool stopAfterCurrentAssociation() override { return stop.load(); }
  void notifyInstanceStored(const OFString&, const OFString&, const OFString&, DcmDataset*) const override { ++stored; }
  OFBool checkCallingAETitleAccepted(const OFString& calling) override {
    const bool ok = std::string(calling.c_str()) == peer_ae_;
    if (!ok) ++refused_associations;
    return ok;
  }
  OFBool checkCallingHostAccepted(const OFString& host) override {
    const bool ok = peer_host_.empty() || std::string(host.c_str()) == peer_host_;
    if (!ok) ++refused_associations;
    return ok;
  }
  Uint16 checkAndProcessSTORERequest(const T_DIMSE_C_StoreRQ& rq, DcmFileFormat& file) override {
    if (file.getDataset() == nullptr || !requested_instance(rq_, *file.getDataset())) {
      ++refused_instances;
      return STATUS_STORE_Refused_NotAuthorized;
    }
    return DcmStorageSCP::checkAndProcessSTORERequest(rq, file);
  }

 private:
  RetrieveRequest rq_;
  std::string peer_ae_, peer_host_;
};

StorageListener::StorageListener(const RetrieveRequest& rq, const std::string& ae, const std::string& peer_ae,
                                 const PacsOptions& o)
    : scp_(std::make_unique<SpoolScp>(rq, peer_ae, o.accept_from)) {
  const std::string& folder = rq.folder;
  const int port = rq.move_port;
  SpoolScp& scp = *scp_;
  tls_.set_up(o, true);
  if (tls_) scp.getConfig().setTransportLayer(tls_.get());
  scp.setPort(static_cast<Uint16>(port));
  scp.setAETitle(ae.c_str());
  scp.setOutputDirectory(folder.c_str());
  scp.setDirectoryGenerationMode(DcmStorageSCP::DGM_NoSubdirectory);
  scp.setFilenameGenerationMode(DcmStorageSCP::FGM_ShortUniquePseudoRandom);
  scp.setConnectionBlockingMode(DUL_NOBLOCK);
  scp.setConnectionTimeout(1);
  scp.setACSETimeout(static_cast<Uint32>(o.timeout_s));
  scp.setDIMSETimeout(static_cast<Uint32>(o.timeout_s));
  scp.setMaxReceivePDULength(static_cast<Uint32>(o.max_pdu));
  scp.setHostLookupEnabled(OFFalse);
  OFList<OFString> xfers = offered_transfer_syntaxes();
  // DcmStorageSCP accepts C-ECHO already; an abstract syntax twice makes the profile invalid.
  OFCondition added = EC_Normal;
  for (const char* uid : retrieved_storage_classes())
    if (added.good()) added = scp.addPresentationContext(uid, xfers);
  if (added.bad())
    throw InputError(std::string("cannot set up cranio's storage SCP (") + added.text() + ")", ErrorContext(folder));
  thread_ = std::thread([this] {
    const OFCondition c = scp_->listen();
    if (c.bad()) {
      listen_error_ = c.text();
      listening_failed_ = true;
    }
  });
  // listen() binds at once; give it the moment it needs, then check.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  if (listening_failed_) {
    thread_.join();
    finished_ = true;
    throw InputError("cannot listen on port " + std::to_string(port) + " for C-MOVE (" + listen_error_ + ")",
                     ErrorContext(folder), "choose a free --move-port, one the PACS has as cranio's address");
  }
}

int StorageListener::finish() {
  if (!finished_) {
    scp_->stop = true;
    thread_.join();
    finished_ = true;
  }
  return scp_->stored.load();
}

int StorageListener::refused_instances() const {
  return scp_->refused_instances.load();
}

int StorageListener::refused_associations() const {
  return scp_->refused_associations.load();
}

StorageListener::~StorageListener() {
  finish();
}

}  // namespace cranio::segmentation_detail
