// Internals of the PACS client shared by pacs_client.cpp and
// pacs_storage_scp.cpp. DCMTK types appear only here and in those files.
#pragma once

#include <cranio/pacs.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/ofstd/oflist.h>
#include <dcmtk/ofstd/ofstring.h>

namespace cranio::segmentation_detail {

// The transfer syntaxes cranio offers and accepts: uncompressed and the
// lossless compressions it can decode.
OFList<OFString> offered_transfer_syntaxes();
// The storage SOP classes cranio accepts from a PACS (C-GET sub-operations, C-MOVE).
const std::vector<const char*>& retrieved_storage_classes();

class SpoolScp;

// cranio's storage SCP for one C-MOVE: listens on `port` as `ae` from
// construction, writes what arrives into `folder` (names without UIDs),
// and stops in finish(), which returns the number of files stored. Throws
// InputError when the port cannot be opened.
class StorageListener {
 public:
  StorageListener(const std::string& folder, const std::string& ae, int port, const PacsOptions& options);
  ~StorageListener();
  StorageListener(const StorageListener&) = delete;
  StorageListener& operator=(const StorageListener&) = delete;
  int finish();

 private:
  std::unique_ptr<SpoolScp> scp_;
  std::thread thread_;
  std::atomic<bool> listening_failed_{false};
  std::string listen_error_;  // written by the thread before listening_failed_
  bool finished_ = false;
};

}  // namespace cranio::segmentation_detail
