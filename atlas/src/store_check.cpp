// `check_store`: every catalog row against the files it names.
#include <cranio/atlas.h>
#include <cranio/core.h>
#include <cranio/core/durable.h>
#include <cranio/core/privacy.h>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "catalog.h"
#include "pseudonym_key.h"
#include "store_access.h"
#include "store_internal.h"
#include "stored_face.h"

namespace cranio {
namespace fs = std::filesystem;
using namespace atlas_detail;

namespace {

void check_access(const std::string& folder, const PrivacyOptions& privacy, CheckReport& r) {
  r.open_to_others = open_to_others(folder);
  if (!r.open_to_others.empty()) {
    r.consistent = false;
    r.problems.push_back(
        std::to_string(r.open_to_others.size()) +
        " files and folders of the store can be read by every user of the machine (first: " + r.open_to_others.front() +
        "); fix with chmod -R go-rwx on the store, or g-w,o-rwx for "
        "a group store");
  }
  std::error_code ec;
  Catalog c(folder, false, false);
  if (read_key_record(c).layers > 0 && !fs::exists(key_file_path(folder, privacy), ec)) {
    r.key_file = "missing";
    return;
  }
  try {
    (void)store_key(folder, privacy);
    r.key_file = "private";
  } catch (const Error& e) {
    r.key_file = e.problem();
    r.consistent = false;
    r.problems.push_back("key file: " + e.problem() + (e.hint().empty() ? "" : " (" + e.hint() + ")"));
  }
}

}  // namespace

CheckReport check_store(const std::string& folder, const PrivacyOptions& privacy) {
  CheckReport r;
  auto problem = [&](const std::string& p) {
    r.consistent = false;
    r.problems.push_back(p);
  };
  Catalog c(folder, false, false);
  {
    Stmt q = c.stmt("PRAGMA integrity_check");
    if (q.step() && q.text(0) != "ok") problem("SQLite integrity check: " + q.text(0));
  }
  std::set<std::string> referenced;
  std::vector<std::pair<std::string, BinRow>> bins;
  {
    Stmt q = c.stmt("SELECT name FROM bins");
    std::vector<std::string> names;
    while (q.step()) names.push_back(q.text(0));
    for (const auto& n : names) bins.emplace_back(n, read_bin(c, n));
  }
  for (const auto& [name, b] : bins) {
    referenced.insert(b.mesh_file);
    const fs::path mesh = fs::path(folder) / b.mesh_file;
    std::error_code ec;
    if (!fs::exists(mesh, ec)) {
      problem("bin " + name + ": atlas mesh " + b.mesh_file + " is missing");
    } else if (sha256_hex(read_file_bytes(mesh)) != b.mesh_sha256) {
      problem("bin " + name + ": atlas mesh " + b.mesh_file + " does not match its recorded hash");
    }
    Stmt q = c.stmt("SELECT position FROM members WHERE bin = ? ORDER BY position");
    q.bind(1, name);
    int expected = 1;
    while (q.step()) {
      if (q.integer(0) != expected)
        problem("bin " + name + ": member positions are not 1.." + std::to_string(b.members));
      ++expected;
    }
    if (expected - 1 != b.members)
      problem("bin " + name + ": " + std::to_string(expected - 1) + " members recorded, the bin says " +
              std::to_string(b.members));
    Stmt cq = c.stmt("SELECT COUNT(*) FROM convergence WHERE bin = ?");
    cq.bind(1, name);
    if (cq.step() && cq.integer(0) != b.members) problem("bin " + name + ": convergence rows do not match the members");
  }
  {
    Stmt q = c.stmt("SELECT hash, file FROM surfaces");
    while (q.step()) {
      const std::string hash = q.text(0), file = q.text(1);
      referenced.insert(file);
      const fs::path p = fs::path(folder) / file;
      std::error_code ec;
      if (!fs::exists(p, ec))
        problem("surface " + file + " is missing");
      else if (sha256_hex(read_file_bytes(p)) != hash)
        problem("surface " + file + " does not match its hash");
    }
  }
  {
    Stmt q = c.stmt(
        "SELECT COUNT(*) FROM members m LEFT JOIN scans s ON s.hash = m.scan LEFT JOIN surfaces f ON f.hash = "
        "m.surface WHERE s.hash IS NULL OR f.hash IS NULL");
    if (q.step() && q.integer(0) > 0)
      problem(std::to_string(q.integer(0)) + " members refer to unknown scans or surfaces");
  }
  std::error_code ec;
  for (const char* sub : {"bins", "surfaces"})
    for (fs::recursive_directory_iterator it(fs::path(folder) / sub, ec), end; it != end; it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      const std::string rel = fs::relative(it->path(), folder, ec).string();
      if (!referenced.count(rel)) ++r.orphan_files;
    }
  check_access(folder, privacy, r);
  return r;
}

}  // namespace cranio
