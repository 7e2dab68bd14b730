// Reading the store: bins, their convergence and rosters, and atlases.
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
#include "store_internal.h"
#include "stored_face.h"

namespace cranio {
namespace fs = std::filesystem;
using namespace atlas_detail;

namespace {

BinSummary summary_of(Catalog& c, const std::string& name) {
  BinSummary s;
  s.name = name;
  {
    Stmt q = c.stmt("SELECT members, revision, updated, statistic FROM bins WHERE name = ?");
    q.bind(1, name);
    if (!q.step())
      throw InputError("bin " + name + " has no members", ErrorContext(c.folder(), "", "--bin"),
                       "cranio atlas list shows the bins that have members");
    s.members = q.integer(0);
    s.revision = q.integer(1);
    s.updated = q.text(2);
    s.statistic = q.text(3);
  }
  {
    Stmt q = c.stmt(
        "SELECT m.position, s.age_months, s.sex, m.added FROM members m JOIN scans s ON s.hash = m.scan "
        "WHERE m.bin = ? ORDER BY m.position");
    q.bind(1, name);
    while (q.step())
      s.roster.push_back(
          {q.integer(0), q.null(1) ? std::numeric_limits<double>::quiet_NaN() : q.real(1), q.text(2), q.text(3)});
  }
  Stmt q = c.stmt(
      "SELECT position, d_coordinate, d_normal, d_mean, d_gaussian, registration_rms, registration_converged, "
      "registration_iterations, seconds FROM convergence WHERE bin = ? ORDER BY position");
  q.bind(1, name);
  while (q.step()) {
    MergeMeasures m;
    m.members = q.integer(0);
    m.d_coordinate = q.real(1);
    m.d_normal = q.real(2);
    m.d_mean = q.real(3);
    m.d_gaussian = q.real(4);
    m.registration_rms = q.real(5);
    m.registration_converged = q.integer(6) != 0;
    m.registration_iterations = q.integer(7);
    m.seconds = q.real(8);
    s.convergence.push_back(m);
  }
  return s;
}

}  // namespace

std::vector<BinSummary> list_store(const std::string& folder) {
  Catalog c(folder, false, false);
  std::vector<std::string> names;
  {
    Stmt q = c.stmt("SELECT name FROM bins ORDER BY sex, age_lo");
    while (q.step()) names.push_back(q.text(0));
  }
  std::vector<BinSummary> out;
  for (const std::string& n : names) out.push_back(summary_of(c, n));
  return out;
}

BinSummary show_bin(const std::string& folder, const std::string& bin) {
  Catalog c(folder, false, false);
  return summary_of(c, bin);
}

// A writer removes the revision it replaced right after its commit, so a
// reader that read the row just before may find its file gone: it reads the
// row again and loads the revision now committed. A failure with the row
// unchanged is real damage and is reported.
Atlas load_atlas(const std::string& folder, const std::string& bin) {
  Catalog c(folder, false, false);
  constexpr int kAttempts = 20;  // each retry means another revision landed meanwhile
  for (int attempt = 1;; ++attempt) {
    const BinRow b = read_bin(c, bin);
    if (!b.exists)
      throw InputError("bin " + bin + " has no members", ErrorContext(folder, "", "--bin"),
                       "cranio atlas list shows the bins that have members");
    try {
      return load_bin_atlas(folder, bin, b);
    } catch (const InputError&) {
      if (attempt < kAttempts && !unchanged(read_bin(c, bin), b)) continue;
      throw;
    }
  }
}

}  // namespace cranio
