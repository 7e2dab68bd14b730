#include "test_pki.h"

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace cranio::test {
namespace fs = std::filesystem;

namespace {

void openssl(const std::string& args) {
  if (std::system(("openssl " + args + " >/dev/null 2>&1").c_str()) != 0)
    throw std::runtime_error("openssl " + args + " failed");
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

void make_ca(const fs::path& dir, const std::string& name) {
  openssl("req -x509 -newkey rsa:2048 -sha256 -nodes -days 2 -subj '/CN=" + name + "' -keyout " +
          q(dir / (name + ".key")) + " -out " + q(dir / (name + ".crt")));
}

void make_leaf(const fs::path& dir, const std::string& name, const std::string& ca) {
  const fs::path ext = dir / (name + ".ext");
  std::ofstream(ext) << "subjectAltName=IP:127.0.0.1,DNS:localhost\nbasicConstraints=CA:FALSE\n"
                        "keyUsage=digitalSignature,keyEncipherment\nextendedKeyUsage=serverAuth,clientAuth\n";
  openssl("req -newkey rsa:2048 -sha256 -nodes -subj '/CN=" + name + "' -keyout " + q(dir / (name + ".key")) +
          " -out " + q(dir / (name + ".csr")));
  openssl("x509 -req -sha256 -days 2 -in " + q(dir / (name + ".csr")) + " -CA " + q(dir / (ca + ".crt")) + " -CAkey " +
          q(dir / (ca + ".key")) + " -CAcreateserial -extfile " + q(ext) + " -out " + q(dir / (name + ".crt")));
}

}  // namespace

bool openssl_installed() {
  return std::system("openssl version >/dev/null 2>&1") == 0;
}

TestPki make_test_pki(const fs::path& dir) {
  fs::create_directories(dir);
  make_ca(dir, "test-ca");
  make_ca(dir, "rogue-ca");
  make_leaf(dir, "pacs", "test-ca");
  make_leaf(dir, "cranio", "test-ca");
  make_leaf(dir, "intruder", "rogue-ca");
  return {dir / "test-ca.crt", dir / "pacs.crt",     dir / "pacs.key",     dir / "cranio.crt",
          dir / "cranio.key",  dir / "rogue-ca.crt", dir / "intruder.crt", dir / "intruder.key"};
}

}  // namespace cranio::test
