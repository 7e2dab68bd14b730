// A test public-key infrastructure for DICOM TLS, made with the openssl
// command: a CA with a server (the PACS) and a client (cranio)
// certificate, and a second, untrusted CA with a certificate of its own.
// RSA 2048, SHA-256, valid for two days, subjectAltName 127.0.0.1 and
// localhost; PEM files, keys unencrypted.
#pragma once

#include <filesystem>

namespace cranio::test {

struct TestPki {
  std::filesystem::path ca;                       // the trusted CA's certificate
  std::filesystem::path server_cert, server_key;  // signed by ca
  std::filesystem::path client_cert, client_key;  // signed by ca
  std::filesystem::path rogue_ca;                 // another CA
  std::filesystem::path rogue_cert, rogue_key;    // signed by rogue_ca
};

bool openssl_installed();
// Writes the files under `dir`; throws std::runtime_error when openssl fails.
TestPki make_test_pki(const std::filesystem::path& dir);

}  // namespace cranio::test
