// DICOM TLS through DCMTK's DcmTLSTransportLayer. Peer certificates are
// required and verified against [pacs] tls_ca_file unless
// tls_verify_peer is off; the cipher suites are a DICOM TLS security
// profile (by default BCP 195 non-downgrading: TLS 1.2 or later, four
// AES-GCM suites with forward secrecy).
#include "pacs_tls.h"

#include <filesystem>
#include <fstream>

// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmtls/tlslayer.h>

namespace cranio::segmentation_detail {

namespace {

DcmTLSSecurityProfile profile_of(const std::string& name) {
  if (name == "bcp195") return TSP_Profile_BCP195;
  if (name == "bcp195-nd") return TSP_Profile_BCP195_ND;
  if (name == "bcp195-extended") return TSP_Profile_BCP195_Extended;
  throw ConfigError("unknown TLS profile '" + name + "'", ErrorContext("", "", "pacs.tls_profile"),
                    "use bcp195-nd, bcp195 or bcp195-extended");
}

// A PEM file the layer needs: named in [pacs] and readable.
const char* pem_file(const std::string& path, const char* key) {
  const std::string field = std::string("pacs.") + key;
  if (path.empty())
    throw ConfigError("[pacs] tls is on but " + std::string(key) + " is not set", ErrorContext("", "", field),
                      "set [pacs] tls_certificate, tls_private_key and tls_ca_file (PEM files)");
  if (!std::ifstream(path))
    throw ConfigError("cannot read the TLS file", ErrorContext(path, "", field),
                      "check the path and that cranio's user may read it");
  return path.c_str();
}

void check(const OFCondition& c, const std::string& path, const char* key, const char* what) {
  if (c.bad())
    throw ConfigError(std::string("not a usable ") + what + " (" + c.text() + ")",
                      ErrorContext(path, "", std::string("pacs.") + key), "give a PEM file");
}

}  // namespace

TlsLayer::TlsLayer() = default;
TlsLayer::~TlsLayer() = default;

DcmTransportLayer* TlsLayer::get() const {
  return layer_.get();
}

void TlsLayer::set_up(const PacsOptions& o, bool acceptor) {
  if (!o.tls) return;
  const DcmTLSSecurityProfile profile = profile_of(o.tls_profile);
  auto layer = std::make_unique<DcmTLSTransportLayer>(acceptor ? NET_ACCEPTOR : NET_REQUESTOR, nullptr, OFFalse);
  if (!*layer) throw EnvironmentError("OpenSSL could not set up a TLS context", ErrorContext("", "", "pacs.tls"));
  if (layer->setTLSProfile(profile).bad() || layer->activateCipherSuites().bad())
    throw ConfigError("the TLS profile's cipher suites are not available in this OpenSSL",
                      ErrorContext("", "", "pacs.tls_profile"), "try tls_profile = \"bcp195\"");
  check(layer->addTrustedCertificateFile(pem_file(o.tls_ca_file, "tls_ca_file"), DCF_Filetype_PEM), o.tls_ca_file,
        "tls_ca_file", "CA certificate file");
  check(layer->setCertificateFile(pem_file(o.tls_certificate, "tls_certificate"), DCF_Filetype_PEM), o.tls_certificate,
        "tls_certificate", "certificate");
  // OpenSSL checks the key against the certificate as it loads it.
  const OFCondition key = layer->setPrivateKeyFile(pem_file(o.tls_private_key, "tls_private_key"), DCF_Filetype_PEM);
  if (key.bad() && std::string(key.text()).find("mismatch") == std::string::npos)
    check(key, o.tls_private_key, "tls_private_key", "private key (unencrypted PEM)");
  if (key.bad() || !layer->checkPrivateKeyMatchesCertificate())
    throw ConfigError("the private key does not belong to the certificate",
                      ErrorContext(o.tls_private_key, "", "pacs.tls_private_key"),
                      "give the key that [pacs] tls_certificate was issued for");
  layer->setCertificateVerification(o.tls_verify_peer ? DCV_requireCertificate : DCV_ignoreCertificate);
  layer_ = std::move(layer);
}

std::string tls_failure_hint(const std::string& reason) {
  if (reason.find("certificate verify failed") != std::string::npos)
    return "the PACS's certificate is not signed by a CA in [pacs] tls_ca_file: give the CA that issued it";
  return "check that the PACS speaks DICOM TLS on this port and trusts cranio's certificate ([pacs] "
         "tls_certificate), and that [pacs] tls_ca_file holds the CA of the PACS's certificate";
}

}  // namespace cranio::segmentation_detail
