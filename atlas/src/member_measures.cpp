// The members' measures in the catalog (table member_measures, made on
// first use: stores made before it have none) and the stored surfaces they
// are measured on.
#include <cranio/atlas.h>
#include <cranio/io/mesh_io.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "catalog.h"

namespace cranio {
namespace fs = std::filesystem;
using namespace atlas_detail;

namespace {

bool has_table(Catalog& c) {
  Stmt q = c.stmt("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'member_measures'");
  return q.step();
}

std::set<int> member_positions(Catalog& c, const std::string& bin) {
  std::set<int> out;
  Stmt q = c.stmt("SELECT position FROM members WHERE bin = ?");
  q.bind(1, bin);
  while (q.step()) out.insert(q.integer(0));
  if (out.empty())
    throw InputError("bin " + bin + " has no members", ErrorContext(c.folder(), "", "--bin"),
                     "cranio atlas list shows the bins that have members");
  return out;
}

}  // namespace

std::vector<std::pair<int, Mesh>> read_bin_surfaces(const std::string& folder, const std::string& bin,
                                                    const std::vector<int>& positions) {
  Catalog c(folder, false, false);
  (void)member_positions(c, bin);
  std::vector<std::pair<int, Mesh>> out;
  Stmt q = c.stmt(
      "SELECT m.position, f.file FROM members m JOIN surfaces f ON f.hash = m.surface WHERE m.bin = ? "
      "ORDER BY m.position");
  q.bind(1, bin);
  while (q.step()) {
    const int position = q.integer(0);
    if (!positions.empty() && std::find(positions.begin(), positions.end(), position) == positions.end()) continue;
    out.emplace_back(position, read_mesh(fs::path(folder) / q.text(1)));
  }
  return out;
}

std::vector<MemberMeasures> read_member_measures(const std::string& folder, const std::string& bin,
                                                 const std::string& method) {
  Catalog c(folder, false, false);
  std::vector<MemberMeasures> out;
  if (!has_table(c)) return out;
  Stmt q =
      c.stmt("SELECT position, name, value FROM member_measures WHERE bin = ? AND method = ? ORDER BY position, name");
  q.bind(1, bin).bind(2, method);
  while (q.step()) {
    const int position = q.integer(0);
    if (out.empty() || out.back().position != position) out.push_back(MemberMeasures{position, {}});
    if (!q.null(2)) out.back().values[q.text(1)] = q.real(2);
  }
  return out;
}

void record_member_measures(const std::string& folder, const std::string& bin, const std::string& method,
                            const std::vector<MemberMeasures>& measures, const StoreOptions& store) {
  Catalog c(folder, false, true, store);
  Transaction tx(c);
  const std::set<int> positions = member_positions(c, bin);
  c.exec(
      "CREATE TABLE IF NOT EXISTS member_measures(bin TEXT NOT NULL, position INTEGER NOT NULL, method TEXT NOT "
      "NULL, name TEXT NOT NULL, value REAL, PRIMARY KEY(bin, position, name))");
  for (const MemberMeasures& m : measures) {
    if (!positions.contains(m.position))
      throw InputError("bin " + bin + " has no member " + std::to_string(m.position),
                       ErrorContext(folder, "", "--bin"));
    c.stmt("DELETE FROM member_measures WHERE bin = ? AND position = ?").bind(1, bin).bind(2, m.position).step();
    // A row for the member itself, so that one that gives no measure is
    // not measured again on every use.
    c.stmt("INSERT INTO member_measures VALUES (?, ?, ?, '', NULL)")
        .bind(1, bin)
        .bind(2, m.position)
        .bind(3, method)
        .step();
    for (const auto& [name, value] : m.values) {
      if (name.empty()) continue;
      Stmt s = c.stmt("INSERT INTO member_measures VALUES (?, ?, ?, ?, ?)");
      s.bind(1, bin).bind(2, m.position).bind(3, method).bind(4, name);
      if (std::isfinite(value)) s.bind(5, value);
      s.step();
    }
  }
  tx.commit();
}

}  // namespace cranio
