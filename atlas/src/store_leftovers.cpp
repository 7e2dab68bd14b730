#include "store_leftovers.h"

#include <cranio/atlas.h>

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "store_internal.h"

namespace cranio::atlas_detail {
namespace fs = std::filesystem;

namespace {

constexpr const char* kPrefix = ".incoming-";

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "host";
  std::string out(name);
  for (char& ch : out)
    if (ch == '-' || ch == '/') ch = '_';  // '-' separates the name's fields
  return out;
}

// Whether a staged file's name (or that of the temporary file it was being
// written through) says it was staged by a process of this host that no
// longer runs.
bool staged_by_a_dead_process(std::string name, const std::string& host) {
  // write_mesh's own temporary of a staged file: ".<staged name>.tmp.<pid>.<n>".
  if (name.rfind("..", 0) == 0) name.erase(0, 1);
  const std::string head = kPrefix + host + "-";
  if (name.rfind(head, 0) != 0) return false;
  char* end = nullptr;
  const long pid = std::strtol(name.c_str() + head.size(), &end, 10);
  if (pid <= 0 || end == nullptr || *end != '-') return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// The revision number of "rev_N.vtp", or -1.
int revision_of(const std::string& name) {
  if (name.rfind("rev_", 0) != 0 || name.size() < 9 || name.substr(name.size() - 4) != ".vtp") return -1;
  char* end = nullptr;
  const long n = std::strtol(name.c_str() + 4, &end, 10);
  return end != nullptr && std::string(end) == ".vtp" ? static_cast<int>(n) : -1;
}

}  // namespace

std::string staging_name(const std::string& ext) {
  static thread_local std::mt19937_64 rng(std::random_device{}());
  return kPrefix + host_name() + "-" + std::to_string(::getpid()) + "-" + std::to_string(rng()) + ext;
}

int remove_add_leftovers(Catalog& c, const std::string& folder) {
  const std::string host = host_name();
  int removed = 0;
  std::error_code ec;
  auto remove = [&](const fs::path& p) {
    if (fs::remove(p, ec)) ++removed;
  };
  for (const char* sub : {"bins", "surfaces"})
    for (fs::recursive_directory_iterator it(fs::path(folder) / sub, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_regular_file(ec) && staged_by_a_dead_process(it->path().filename().string(), host)) remove(it->path());
  Stmt q = c.stmt("SELECT name, revision FROM bins");
  while (q.step()) {
    const std::string bin = q.text(0);
    const int current = q.integer(1);
    for (const fs::directory_entry& e : fs::directory_iterator(fs::path(folder) / "bins" / bin, ec)) {
      const int n = revision_of(e.path().filename().string());
      if (n >= 0 && n < current) remove(e.path());
    }
    ec.clear();
  }
  return removed;
}

}  // namespace cranio::atlas_detail

namespace cranio {

int tidy_store(const std::string& folder) {
  atlas_detail::Catalog c(folder, false, false);
  return atlas_detail::remove_add_leftovers(c, folder);
}

}  // namespace cranio
