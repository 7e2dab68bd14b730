// The store's shared steps (store_internal.h).
#include <cranio/atlas.h>
#include <cranio/core.h>
#include <cranio/core/durable.h>
#include <cranio/core/privacy.h>
#include <cranio/io.h>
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
#include "store_access.h"
#include "store_internal.h"
#include "stored_face.h"

namespace cranio::atlas_detail {
namespace fs = std::filesystem;

// Every parameter that changes a merge: [atlas] and its nested sections,
// except how the store writes ([atlas.store]) and its face cut.
std::string parameters_text(const AtlasOptions& o) {
  ConfigDocument doc;
  write_tree(doc, "atlas", o);
  // The face cut and its plane are the store's (meta), not a bin's.
  std::erase_if(doc.sections, [](const auto& kv) {
    const std::string& name = kv.first;
    return name == "atlas.store" || name == "atlas.member_measures" || name.rfind("atlas.face_cut", 0) == 0 ||
           name.rfind("atlas.face_plane", 0) == 0;
  });
  return to_toml(doc);
}

// One step of a durable update done: the file's data or the folder's
// entries synced (when the store is durable), then a crash point for the
// fault-injection test (core/durable.h).
void durable_step(const fs::path& path, const StoreOptions& s) {
  if (s.fsync) {
    std::error_code ec;
    if (fs::is_directory(path, ec))
      sync_folder(path);
    else
      sync_file(path);
  }
  crash_point();
}

BinRow read_bin(Catalog& c, const std::string& name) {
  Stmt s = c.stmt("SELECT members, revision, mesh_file, mesh_sha256, parameters, statistic FROM bins WHERE name = ?");
  s.bind(1, name);
  BinRow b;
  if (s.step()) {
    b.exists = true;
    b.members = s.integer(0);
    b.revision = s.integer(1);
    b.mesh_file = s.text(2);
    b.mesh_sha256 = s.text(3);
    b.parameters = s.text(4);
    b.statistic = s.text(5);
  }
  return b;
}

Atlas load_bin_atlas(const std::string& folder, const std::string& bin, const BinRow& b) {
  const fs::path file = fs::path(folder) / b.mesh_file;
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError("the atlas mesh of bin " + bin + " is missing", ErrorContext(file.string()),
                     "run cranio atlas check; cranio atlas rebuild --bin " + bin + " restores it");
  if (sha256_hex(read_file_bytes(file)) != b.mesh_sha256)
    throw InputError("the atlas mesh of bin " + bin + " does not match the catalog", ErrorContext(file.string()),
                     "cranio atlas rebuild --bin " + bin + " restores it from the members");
  const AtlasSpread statistic = b.statistic == "second_pass" ? AtlasSpread::SecondPass : AtlasSpread::Streaming;
  Atlas a = atlas_from_mesh(read_mesh(file), b.members, statistic);
  a.revision = b.revision;
  a.revision_sha256 = b.mesh_sha256;
  return a;
}

// The member surfaces of a bin, in merge order.
std::vector<Mesh> read_members(Catalog& c, const std::string& folder, const std::string& bin) {
  std::vector<Mesh> out;
  Stmt q =
      c.stmt("SELECT f.file FROM members m JOIN surfaces f ON f.hash = m.surface WHERE m.bin = ? ORDER BY m.position");
  q.bind(1, bin);
  while (q.step()) out.push_back(read_mesh(fs::path(folder) / q.text(0)));
  return out;
}

// A member's pose (its frame -> the atlas's) as 13 numbers: s, R row by row, t.
std::string pose_text(const Similarity& p) {
  std::string out;
  char buf[32];
  auto put = [&](double v) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out += (out.empty() ? "" : " ") + std::string(buf);
  };
  put(p.scale);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) put(p.R(r, c));
  for (int k = 0; k < 3; ++k) put(p.t(k));
  return out;
}

Similarity parse_pose(const std::string& text, const std::string& folder) {
  std::istringstream in(text);
  Similarity p;
  in >> p.scale;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in >> p.R(r, c);
  for (int k = 0; k < 3; ++k) in >> p.t(k);
  if (!in)
    throw InputError("a member pose in the catalog is damaged", ErrorContext(folder),
                     "cranio atlas rebuild restores it");
  return p;
}

std::vector<Similarity> read_poses(Catalog& c, const std::string& bin) {
  std::vector<Similarity> out;
  Stmt q = c.stmt("SELECT pose FROM members WHERE bin = ? ORDER BY position");
  q.bind(1, bin);
  while (q.step()) out.push_back(parse_pose(q.text(0), c.folder()));
  return out;
}

// The registration RMS of the bin's merged members (the first has none).
std::vector<double> read_member_rms(Catalog& c, const std::string& bin) {
  std::vector<double> out;
  Stmt q = c.stmt("SELECT registration_rms FROM convergence WHERE bin = ? AND position > 1 ORDER BY position");
  q.bind(1, bin);
  while (q.step()) out.push_back(q.real(0));
  return out;
}

void store_poses(Catalog& c, const std::string& bin, const std::vector<Similarity>& poses) {
  for (std::size_t i = 0; i < poses.size(); ++i)
    c.stmt("UPDATE members SET pose = ? WHERE bin = ? AND position = ?")
        .bind(1, pose_text(poses[i]))
        .bind(2, bin)
        .bind(3, static_cast<int>(i + 1))
        .step();
}

// Writes an atlas revision; returns (relative path, sha256).
std::pair<std::string, std::string> write_revision(const std::string& folder, const std::string& bin,
                                                   const Atlas& atlas, int revision, const StoreOptions& s) {
  const std::string rel = "bins/" + bin + "/rev_" + std::to_string(revision) + ".vtp";
  const fs::path file = fs::path(folder) / rel;
  make_store_folder(file.parent_path(), folder);
  write_mesh(atlas_to_mesh(atlas), file);
  protect_store_file(file, folder);
  durable_step(file, s);
  durable_step(file.parent_path(), s);
  return {rel, sha256_hex(read_file_bytes(file))};
}

void store_convergence(Catalog& c, const std::string& bin, int position, const MergeMeasures& m) {
  c.stmt(
       "INSERT OR REPLACE INTO convergence(bin, position, d_coordinate, d_normal, d_mean, d_gaussian, "
       "registration_rms, registration_converged, registration_iterations, seconds) VALUES (?,?,?,?,?,?,?,?,?,?)")
      .bind(1, bin)
      .bind(2, position)
      .bind(3, m.d_coordinate)
      .bind(4, m.d_normal)
      .bind(5, m.d_mean)
      .bind(6, m.d_gaussian)
      .bind(7, m.registration_rms)
      .bind(8, m.registration_converged ? 1 : 0)
      .bind(9, m.registration_iterations)
      .bind(10, m.seconds)
      .step();
}

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

// True when the folder holds only what an init that was killed before its
// catalog was renamed into place leaves: the empty bins/ and surfaces/ folders
// and a partial catalog with its journal. Such a folder is taken as empty, so a rerun works.
bool left_by_an_interrupted_init(const fs::path& folder) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folder, ec)) {
    const std::string name = e.path().filename().string();
    const bool empty_dir = (name == "bins" || name == "surfaces") && e.is_directory(ec) && fs::is_empty(e.path(), ec);
    const bool partial = name.rfind("catalog.sqlite.partial", 0) == 0 && e.is_regular_file(ec);  // and -journal
    if (!empty_dir && !partial) return false;
  }
  return !ec;
}

// The bin is where the merge found it: no other process merged into it since.
bool unchanged(const BinRow& now, const BinRow& then) {
  return now.exists == then.exists && now.revision == then.revision && now.mesh_sha256 == then.mesh_sha256;
}

}  // namespace cranio::atlas_detail
