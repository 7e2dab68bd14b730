#include "orthanc_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace cranio::test {
namespace fs = std::filesystem;

namespace {

constexpr const char* kOrthanc = "/usr/sbin/Orthanc";

bool accepts(int port) {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(s);
  return ok;
}

}  // namespace

int free_port() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  close(s);
  return port;
}

bool OrthancServer::installed() {
  return fs::exists(kOrthanc);
}

OrthancServer::OrthancServer(const fs::path& dir, int move_port, std::optional<OrthancTls> tls)
    : dir_(dir), move_port_(move_port), tls_(std::move(tls)) {
  port_ = free_port();
  fs::create_directories(dir_ / "db");
  std::ofstream cfg(dir_ / "orthanc.json");
  cfg << "{\n"
      << "  \"Name\": \"cranio-test\",\n"
      << "  \"StorageDirectory\": \"" << (dir_ / "db").string() << "\",\n"
      << "  \"IndexDirectory\": \"" << (dir_ / "db").string() << "\",\n"
      << "  \"DicomAet\": \"ORTHANC\",\n"
      << "  \"DicomPort\": " << port_ << ",\n"
      << "  \"HttpServerEnabled\": false,\n"
      << "  \"HttpPort\": " << free_port() << ",\n"
      << "  \"RemoteAccessAllowed\": false,\n"
      << "  \"DicomCheckCalledAet\": true,\n"
      << "  \"DicomModalities\": { \"cranio\": { \"AET\": \"CRANIO\", \"Host\": \"127.0.0.1\", \"Port\": " << move_port_
      << ", \"UseDicomTls\": " << (tls_ ? "true" : "false") << " } },\n";
  if (tls_)
    cfg << "  \"DicomTlsEnabled\": true,\n"
        << "  \"DicomTlsCertificate\": \"" << tls_->certificate.string() << "\",\n"
        << "  \"DicomTlsPrivateKey\": \"" << tls_->private_key.string() << "\",\n"
        << "  \"DicomTlsTrustedCertificates\": \"" << tls_->trusted_ca.string() << "\",\n"
        << "  \"DicomTlsRemoteCertificateRequired\": true,\n";
  cfg << "  \"Plugins\": []\n"
      << "}\n";
}

OrthancServer::~OrthancServer() {
  stop();
}

void OrthancServer::start() {
  pid_ = fork();
  if (pid_ == 0) {
    const std::string log = (dir_ / "orthanc.log").string(), cfg = (dir_ / "orthanc.json").string();
    if (std::freopen(log.c_str(), "a", stdout) == nullptr || std::freopen(log.c_str(), "a", stderr) == nullptr)
      _exit(126);
    execl(kOrthanc, kOrthanc, cfg.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 300; ++i) {
    if (accepts(port_)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw std::runtime_error("Orthanc did not start; see " + (dir_ / "orthanc.log").string());
}

void OrthancServer::stop() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

void OrthancServer::load(const std::vector<fs::path>& folders) const {
  std::vector<pid_t> children;
  for (const fs::path& f : folders) {
    const pid_t pid = fork();
    if (pid == 0) {
      if (std::freopen("/dev/null", "w", stdout) == nullptr || std::freopen("/dev/null", "w", stderr) == nullptr)
        _exit(126);
      const std::string port = std::to_string(port_), folder = f.string();
      if (tls_) {
        const std::string key = tls_->loader_key.string(), cert = tls_->loader_certificate.string(),
                          ca = tls_->trusted_ca.string();
        execlp("storescu", "storescu", "-aet", "LOADER", "-aec", "ORTHANC", "+sd", "+r", "-nh", "+tls", key.c_str(),
               cert.c_str(), "+cf", ca.c_str(), "127.0.0.1", port.c_str(), folder.c_str(), static_cast<char*>(nullptr));
      }
      execlp("storescu", "storescu", "-aet", "LOADER", "-aec", "ORTHANC", "+sd", "+r", "-nh", "127.0.0.1", port.c_str(),
             folder.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    children.push_back(pid);
  }
  for (pid_t c : children) {
    int status = 0;
    waitpid(c, &status, 0);
  }
}

}  // namespace cranio::test
