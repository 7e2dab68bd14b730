// A real PACS for the tests: Orthanc (Debian package `orthanc`) started on
// loopback with a temporary configuration and storage, loaded with DCMTK's
// storescu, and stopped when the object goes out of scope.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace cranio::test {

// A TCP port on 127.0.0.1 that nothing listens on right now.
int free_port();

// DICOM TLS for Orthanc's own port and its associations to cranio: its
// certificate and key, the CA it trusts (peers must present a certificate
// it signed), and the client certificate storescu loads the PACS with.
struct OrthancTls {
  std::filesystem::path certificate, private_key, trusted_ca;
  std::filesystem::path loader_certificate, loader_key;
};

class OrthancServer {
 public:
  // Writes the configuration under `dir` (DICOM port, AE "ORTHANC", and a
  // modality entry for cranio's SCP: AE "CRANIO" at 127.0.0.1:move_port);
  // with `tls`, the port speaks DICOM TLS only.
  OrthancServer(const std::filesystem::path& dir, int move_port, std::optional<OrthancTls> tls = std::nullopt);
  ~OrthancServer();
  OrthancServer(const OrthancServer&) = delete;
  OrthancServer& operator=(const OrthancServer&) = delete;

  static bool installed();  // /usr/sbin/Orthanc exists
  void start();             // returns when the DICOM port accepts connections
  void stop();              // SIGTERM, then waits
  // storescu of every file under each folder, one association per folder, in parallel.
  void load(const std::vector<std::filesystem::path>& folders) const;
  [[nodiscard]] int port() const { return port_; }

 private:
  std::filesystem::path dir_;
  int port_ = 0, move_port_ = 0;
  int pid_ = -1;
  std::optional<OrthancTls> tls_;
};

}  // namespace cranio::test
