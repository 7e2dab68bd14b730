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

#include "pacs_tls.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcitem.h>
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

// DcmSCU with its TLS hook (protected in DcmSCU) open to connect().
class Scu : public DcmSCU {
 public:
  using DcmSCU::useSecureConnection;
};

// Opens an association offering `contexts`, over TLS when [pacs] tls is on
// (`tls` is set up here and must outlive `scu`); throws InputError when the
// PACS cannot be reached, fails the TLS handshake or refuses it.
void connect(Scu& scu, TlsLayer& tls, const PacsNode& n, const PacsOptions& o,
             const std::vector<std::pair<const char*, T_ASC_SC_ROLE>>& contexts);

// The accepted presentation context of a SOP class; throws InputError when
// the PACS refused it.
T_ASC_PresentationContextID context_for(DcmSCU& scu, const char* uid, const PacsNode& n);

// Runs `f` and, while it throws InputError, again after a growing wait. A
// ConfigError (a TLS file that is missing, say) is not retried.
template <class F>
auto with_retries(const PacsOptions& o, const PacsNode& n, const std::string& what, F f) {
  double wait = o.retry_backoff_s;
  for (int attempt = 1;; ++attempt) {
    try {
      return f(attempt);
    } catch (const ConfigError&) {
      throw;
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

// Whether an instance that arrived is one the retrieval asked for: its
// study, its series, and its SOP instance among rq's (when listed).
bool requested_instance(const RetrieveRequest& rq, DcmItem& dataset);

class SpoolScp;

// cranio's storage SCP for one C-MOVE: listens on rq.move_port as `ae` from
// construction, takes associations only from the AE title `peer_ae` (and
// options.accept_from), writes the instances rq asked for into rq.folder
// (names without UIDs), refuses every other one, and stops in finish(),
// which returns the number of files stored. Throws InputError when the
// port cannot be opened.
class StorageListener {
 public:
  StorageListener(const RetrieveRequest& rq, const std::string& ae, const std::string& peer_ae,
                  const PacsOptions& options);
  ~StorageListener();
  StorageListener(const StorageListener&) = delete;
  StorageListener& operator=(const StorageListener&) = delete;
  int finish();
  [[nodiscard]] int refused_instances() const;
  [[nodiscard]] int refused_associations() const;

 private:
  TlsLayer tls_;  // before scp_: it outlives the listener
  std::unique_ptr<SpoolScp> scp_;
  std::thread thread_;
  std::atomic<bool> listening_failed_{false};
  std::string listen_error_;  // written by the thread before listening_failed_
  bool finished_ = false;
};

}  // namespace cranio::segmentation_detail
