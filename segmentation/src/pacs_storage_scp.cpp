// cranio's storage SCP for C-MOVE: DcmStorageSCP on a thread, in
// non-blocking mode so that it can be stopped once the move is done.
#include <cranio/core/error.h>

#include <chrono>
#include <filesystem>

#include "pacs_internal.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>
#include <dcmtk/dcmnet/dstorscp.h>

namespace cranio::segmentation_detail {

class SpoolScp : public DcmStorageSCP {
 public:
  std::atomic<bool> stop{false};
  mutable std::atomic<int> stored{0};

 protected:
  OFBool stopAfterConnectionTimeout() override { return stop.load(); }
  OFBool stopAfterCurrentAssociation() override { return stop.load(); }
  void notifyInstanceStored(const OFString&, const OFString&, const OFString&, DcmDataset*) const override { ++stored; }
};

StorageListener::StorageListener(const std::string& folder, const std::string& ae, int port, const PacsOptions& o)
    : scp_(std::make_unique<SpoolScp>()) {
  SpoolScp& scp = *scp_;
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

StorageListener::~StorageListener() {
  finish();
}

}  // namespace cranio::segmentation_detail
