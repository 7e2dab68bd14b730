// Internals of the PACS client shared by pacs_client.cpp, pacs_store.cpp
// and pacs_storage_scp.cpp. DCMTK types appear only here and in those files.
#pragma once

#include <cranio/pacs.h>

#include <cranio/core/error.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmnet/scu.h>
#include <dcmtk/ofstd/oflist.h>
#include <dcmtk/ofstd/ofstring.h>

namespace cranio::segmentation_detail {

// The transfer syntaxes cranio offers and accepts: uncompressed and the
// lossless compressions it can decode.
OFList<OFString> offered_transfer_syntaxes();
// The storage SOP classes cranio accepts from a PACS (C-GET sub-operations, C-MOVE).
const std::vector<const char*>& retrieved_storage_classes();

// The node as messages name it: "AE@host:port", role "pacs".
ErrorContext where(const PacsNode& n);

// Opens an association offering `contexts`; throws InputError when the PACS
// cannot be reached or refuses it.
void connect(DcmSCU& scu, const PacsNode& n, const PacsOptions& o,
             const std::vector<std::pair<const char*, T_ASC_SC_ROLE>>& contexts);

// The accepted presentation context of a SOP class; throws InputError when
// the PACS refused it.
T_ASC_PresentationContextID context_for(DcmSCU& scu, const char* uid, const PacsNode& n);

// Runs `f` and, while it throws InputError, again after a growing wait.
template <class F>
auto with_retries(const PacsOptions& o, const PacsNode& n, const std::string& what, F f) {
  double wait = o.retry_backoff_s;
  for (int attempt = 1;; ++attempt) {
    try {
      return f(attempt);
    } catch (const InputError& e) {
      if (attempt > o.retries)
        throw InputError(what + " failed after " + std::to_string(attempt) + " attempts: " + e.problem(), where(n),
                         e.hint());
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    wait *= 2.0;
  }
}

// One C-FIND (Study Root), with retries; the matches, owned by the caller.
std::vector<std::unique_ptr<DcmDataset>> find(const PacsNode& n, const PacsOptions& o, DcmDataset& keys);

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
