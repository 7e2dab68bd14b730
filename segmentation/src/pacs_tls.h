// DICOM TLS (PS3.15 Annex B) for cranio's associations and listeners:
// DCMTK's dcmtls over Debian's OpenSSL. Private to the PACS client.
#pragma once

#include <cranio/pacs.h>

#include <cranio/core/error.h>

#include <memory>
#include <string>

class DcmTLSTransportLayer;
class DcmTransportLayer;

namespace cranio::segmentation_detail {

// The TLS layer of one association or one listener, set up from [pacs]
// tls_*; empty when [pacs] tls is off. It must outlive the DcmSCU or DcmSCP
// that uses it, so callers declare it first.
class TlsLayer {
 public:
  TlsLayer();
  ~TlsLayer();
  TlsLayer(const TlsLayer&) = delete;
  TlsLayer& operator=(const TlsLayer&) = delete;

  // Loads cranio's certificate and key and the CA certificates the peer's
  // must chain to. `acceptor`: for a listener (the PACS connects to it).
  // Throws ConfigError naming the [pacs] key of a missing, unreadable or
  // mismatched file.
  void set_up(const PacsOptions& options, bool acceptor);
  [[nodiscard]] DcmTransportLayer* get() const;
  explicit operator bool() const { return layer_ != nullptr; }

 private:
  std::unique_ptr<DcmTLSTransportLayer> layer_;
};

// The problem and hint of a failed TLS association, from DCMTK's reason.
std::string tls_failure_hint(const std::string& reason);

}  // namespace cranio::segmentation_detail
