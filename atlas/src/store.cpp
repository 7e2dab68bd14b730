// The atlas store: a folder with catalog.sqlite (WAL), bins/<bin>/rev_N.vtp
// and surfaces/<sha256>.ply.
//
// Updates are atomic: new files are written under temporary names first,
// then one IMMEDIATE transaction renames them into place (never over a
// referenced file) and switches the catalog to them. A refused or failed
// add removes its temporary files; a crash before COMMIT leaves only orphan
// files, which `check` counts and ignores; the catalog still names the old,
// complete state. An add computes its merge outside the write lock and commits only
// if its bin did not change meanwhile (else it computes again), so adds to
// different bins run at once and adds to one bin land one after the other;
// none is lost. Readers are not blocked (WAL).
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
#include "stored_face.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;
using atlas_detail::Catalog;
using atlas_detail::kFormat;
using atlas_detail::now_utc;
using atlas_detail::Stmt;
using atlas_detail::Transaction;
// Every parameter that changes a merge: [atlas] and its nested sections,
// except how the store writes ([atlas.store]) and its face cut.
std::string parameters_text(const AtlasOptions& o) {
  ConfigDocument doc;
  write_tree(doc, "atlas", o);
  doc.sections.erase("atlas.store");
  doc.sections.erase("atlas.face_cut");  // a property of the store (meta), not of a bin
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

struct BinRow {
  bool exists = false;
  int members = 0, revision = 0;
  std::string mesh_file, mesh_sha256, parameters, statistic;
};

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
  return atlas_from_mesh(read_mesh(file), b.members, statistic);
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
  fs::create_directories(file.parent_path());
  write_mesh(atlas_to_mesh(atlas), file);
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

}  // namespace

void init_store(const std::string& folder, const AtlasOptions& options, bool keep_face) {
  std::error_code ec;
  if (fs::exists(fs::path(folder) / "catalog.sqlite", ec))
    throw InputError("a store exists here already", ErrorContext(folder), "use it, or choose a new folder");
  if (fs::exists(folder, ec) && !fs::is_empty(folder, ec) && !left_by_an_interrupted_init(folder))
    throw InputError("the folder is not empty", ErrorContext(folder), "give a new or empty folder for the store");
  (void)bin_for(options.age_edges_months.front(), "F", options);  // validates the age edges
  fs::create_directories(fs::path(folder) / "bins");
  fs::create_directories(fs::path(folder) / "surfaces");
  // The catalog is built under a temporary name and renamed: a store either
  // has a complete catalog or none.
  const fs::path tmp = fs::path(folder) / "catalog.sqlite.partial";
  remove_quietly(tmp);
  remove_quietly(tmp.string() + "-journal");  // a stale journal must not be replayed onto the new file
  {
    sqlite3* db = nullptr;
    if (sqlite3_open(tmp.string().c_str(), &db) != SQLITE_OK) {
      sqlite3_close(db);
      throw InputError("cannot create the catalog", ErrorContext(tmp.string()));
    }
    const std::string schema = R"(
      PRAGMA journal_mode = DELETE;
      CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
      CREATE TABLE subjects(key TEXT PRIMARY KEY, created TEXT NOT NULL);
      CREATE TABLE scans(hash TEXT PRIMARY KEY, subject TEXT NOT NULL REFERENCES subjects(key),
                         age_months REAL, sex TEXT, added TEXT NOT NULL);
      CREATE TABLE surfaces(hash TEXT PRIMARY KEY, scan TEXT NOT NULL REFERENCES scans(hash),
                            file TEXT NOT NULL, vertices INTEGER, faces INTEGER);
      CREATE TABLE bins(name TEXT PRIMARY KEY, sex TEXT NOT NULL, age_lo REAL, age_hi REAL,
                        members INTEGER NOT NULL, revision INTEGER NOT NULL, mesh_file TEXT NOT NULL,
                        mesh_sha256 TEXT NOT NULL, parameters TEXT NOT NULL, software_version TEXT,
                        updated TEXT NOT NULL, statistic TEXT NOT NULL);
      CREATE TABLE members(bin TEXT NOT NULL REFERENCES bins(name), position INTEGER NOT NULL,
                           scan TEXT NOT NULL REFERENCES scans(hash), surface TEXT NOT NULL REFERENCES surfaces(hash),
                           added TEXT NOT NULL, pose TEXT NOT NULL, PRIMARY KEY(bin, position));
      CREATE TABLE convergence(bin TEXT NOT NULL, position INTEGER NOT NULL, d_coordinate REAL, d_normal REAL,
                               d_mean REAL, d_gaussian REAL, registration_rms REAL, registration_converged INTEGER,
                               registration_iterations INTEGER, seconds REAL, PRIMARY KEY(bin, position));
    )";
    char* err = nullptr;
    const bool ok = sqlite3_exec(db, schema.c_str(), nullptr, nullptr, &err) == SQLITE_OK;
    sqlite3_free(err);
    const std::string meta = "INSERT INTO meta VALUES ('format', '" + std::to_string(kFormat) + "'), ('created', '" +
                             now_utc() + "'), ('software_version', '" + version() + "');";
    const bool ok2 = ok && sqlite3_exec(db, meta.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK &&
                     atlas_detail::record_face_policy(db, keep_face, options);
    sqlite3_close(db);
    if (!ok2) throw InputError("cannot create the catalog", ErrorContext(tmp.string()));
  }
  durable_step(tmp, options.store);
  fs::rename(tmp, fs::path(folder) / "catalog.sqlite");
  durable_step(folder, options.store);
  Catalog c(folder, false, true, options.store);
  c.exec("PRAGMA journal_mode = WAL");
}

namespace {

// A file removed when it goes out of scope unless it was renamed away:
// whatever fails before a commit leaves no orphan behind.
struct TempFile {
  fs::path path;
  TempFile() = default;
  explicit TempFile(fs::path p) : path(std::move(p)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() { remove_quietly(path); }
};

// The member surface, written under a temporary name before any
// transaction and renamed to its content address inside the commit.
struct StagedSurface {
  std::string hash, rel;  // sha256 of the PLY bytes; surfaces/<hash>.ply
  TempFile tmp;
};

void stage_surface(const std::string& folder, const Mesh& surface, StagedSurface& out, const StoreOptions& s) {
  std::mt19937_64 rng(std::random_device{}());
  out.tmp.path = fs::path(folder) / "surfaces" / (".incoming-" + std::to_string(rng()) + ".ply");
  write_mesh(surface, out.tmp.path);
  durable_step(out.tmp.path, s);
  out.hash = sha256_hex(read_file_bytes(out.tmp.path));
  out.rel = "surfaces/" + out.hash + ".ply";
}

void refuse_if_present(Catalog& c, const AddRequest& req) {
  Stmt s = c.stmt("SELECT m.bin, m.position FROM scans s JOIN members m ON m.scan = s.hash WHERE s.hash = ?");
  s.bind(1, req.content_hash);
  if (s.step())
    throw InputError("this scan is in the store already (bin " + s.text(0) + ", member " +
                         std::to_string(s.integer(1)) + "); nothing was changed",
                     ErrorContext(req.source), "each scan is merged once; add a different scan");
}

// One merge computed from the bin as it was at `b`, outside any lock; its
// revision file is staged under a temporary name until the commit.
struct Merged {
  BinRow b;  // the state it was computed from
  Atlas atlas;
  MergeMeasures measures;
  std::vector<Similarity> poses;
  int revision = 0;
  fs::path staged;  // bins/<bin>/.incoming-*.vtp
  std::string revision_sha;
};

Merged compute_merge(Catalog& c, const std::string& folder, const std::string& bin, const BinRow& b,
                     const Mesh& surface, const AtlasOptions& o) {
  Merged m;
  m.b = b;
  if (b.exists) {
    m.atlas = load_bin_atlas(folder, bin, b);
    m.atlas.member_rms = read_member_rms(c, bin);
    m.measures = merge_into_atlas(m.atlas, surface, o);
  } else {
    m.atlas = start_atlas(surface, o);
    m.measures.members = 1;
  }
  // The poses of the members, the new one's from its registration.
  m.poses = b.exists ? read_poses(c, bin) : std::vector<Similarity>{};
  m.poses.push_back(b.exists ? m.measures.member_pose : Similarity{});
  if (o.spread == AtlasSpread::SecondPass) {
    std::vector<Mesh> members = b.exists ? read_members(c, folder, bin) : std::vector<Mesh>{};
    members.push_back(surface);
    measure_spread(m.atlas, members, m.poses, o);
  }
  m.revision = b.revision + 1;
  std::mt19937_64 rng(std::random_device{}());
  m.staged = fs::path(folder) / "bins" / bin / (".incoming-" + std::to_string(rng()) + ".vtp");
  fs::create_directories(m.staged.parent_path());
  write_mesh(atlas_to_mesh(m.atlas), m.staged);
  durable_step(m.staged, o.store);
  m.revision_sha = sha256_hex(read_file_bytes(m.staged));
  return m;
}

// The subjects table holds no key as given: "S-" and 16 hex digits of a
// hash keyed with the store's secret (the same person gives the same key in
// this store and an unrelated one elsewhere), or, without a key, of the
// scan's content hash. --keep-identifiers stores the key as given.
std::string stored_subject_key(const std::string& folder, const AddRequest& req) {
  if (req.subject.empty()) return "S-" + req.content_hash.substr(0, 12);
  if (req.keep_identifiers) return req.subject;
  return "S-" + ledger_key(ledger_salt(folder, true), "subject\n" + req.subject).substr(0, 16);
}

// The bin is where the merge found it: no other process merged into it since.
bool unchanged(const BinRow& now, const BinRow& then) {
  return now.exists == then.exists && now.revision == then.revision && now.mesh_sha256 == then.mesh_sha256;
}

// Inside the write transaction: the staged revision renamed into place and
// the catalog rows of the new member.
void commit_rows(Catalog& c, const std::string& folder, const std::string& bin, const BinKey& key,
                 const std::string& params, const AddRequest& req, const std::string& subject_key, const Mesh& surface,
                 const StagedSurface& staged_surface, Merged& m, const StoreOptions& store) {
  const std::string mesh_rel = "bins/" + bin + "/rev_" + std::to_string(m.revision) + ".vtp";
  fs::rename(m.staged, fs::path(folder) / mesh_rel);
  durable_step(fs::path(folder) / "bins" / bin, store);
  if (!m.b.exists) durable_step(fs::path(folder) / "bins", store);  // the bin's new folder
  const std::string& surface_hash = staged_surface.hash;
  const std::string& surface_rel = staged_surface.rel;
  // Content-addressed: an existing file has the same bytes.
  std::error_code ec;
  if (!fs::exists(fs::path(folder) / surface_rel, ec)) {
    fs::rename(staged_surface.tmp.path, fs::path(folder) / surface_rel);
    durable_step(fs::path(folder) / "surfaces", store);
  }
  const std::string now = now_utc();
  c.stmt("INSERT OR IGNORE INTO subjects(key, created) VALUES (?, ?)").bind(1, subject_key).bind(2, now).step();
  c.stmt("INSERT INTO scans(hash, subject, age_months, sex, added) VALUES (?,?,?,?,?)")
      .bind(1, req.content_hash)
      .bind(2, subject_key)
      .bind(3, completed_tenth_months(req.age_months))
      .bind(4, req.sex)
      .bind(5, now)
      .step();
  c.stmt("INSERT OR IGNORE INTO surfaces(hash, scan, file, vertices, faces) VALUES (?,?,?,?,?)")
      .bind(1, surface_hash)
      .bind(2, req.content_hash)
      .bind(3, surface_rel)
      .bind(4, static_cast<int>(surface.V.rows()))
      .bind(5, static_cast<int>(surface.F.rows()))
      .step();
  c.stmt("INSERT INTO members(bin, position, scan, surface, added, pose) VALUES (?,?,?,?,?,?)")
      .bind(1, bin)
      .bind(2, m.atlas.members)
      .bind(3, req.content_hash)
      .bind(4, surface_hash)
      .bind(5, now)
      .bind(6, pose_text(m.poses.back()))
      .step();
  store_poses(c, bin, m.poses);
  store_convergence(c, bin, m.atlas.members, m.measures);
  if (req.ledger) {
    LedgerEntry e = *req.ledger;
    e.state = LedgerState::Added;
    e.bin = bin;
    e.seconds.registration = m.measures.registration_seconds;
    e.seconds.merge = m.measures.seconds - m.measures.registration_seconds;
    atlas_detail::ensure_ledger_schema(c);
    atlas_detail::upsert_ledger(c, e);
  }
  c.stmt(
       "INSERT INTO bins(name, sex, age_lo, age_hi, members, revision, mesh_file, mesh_sha256, parameters, "
       "software_version, updated, statistic) VALUES (?,?,?,?,?,?,?,?,?,?,?,?) ON CONFLICT(name) DO UPDATE SET "
       "members = excluded.members, revision = excluded.revision, mesh_file = excluded.mesh_file, "
       "mesh_sha256 = excluded.mesh_sha256, software_version = excluded.software_version, updated = excluded.updated, "
       "statistic = excluded.statistic")
      .bind(1, bin)
      .bind(2, key.sex)
      .bind(3, key.age_lo)
      .bind(4, key.age_hi)
      .bind(5, m.atlas.members)
      .bind(6, m.revision)
      .bind(7, mesh_rel)
      .bind(8, m.revision_sha)
      .bind(9, params)
      .bind(10, req.software_version)
      .bind(11, now)
      .bind(12, spread_name(m.atlas.statistic))
      .step();
}

}  // namespace

// Merges are computed outside the store's write lock, from a snapshot of
// their bin, so that merges into different bins run at once (the workflow's
// chains; concurrent `atlas add`s). The commit takes the lock and checks
// that no one merged into the bin meanwhile; if someone did, the merge is
// computed again from the new state, so none is lost and the result is as if
// the merges had run one after the other.
AddResult add_to_store(const std::string& folder, const Mesh& surface, const AddRequest& req, const AtlasOptions& o) {
  Catalog c(folder, false, true, o.store);
  if (surface.frame == Frame::Head)
    throw InputError("the surface is in cranio's head frame; the atlas stores patient LPS", ErrorContext(req.source),
                     "add the surface as extracted (cranio surface writes LPS)");
  // The bin from the age as stored (completed tenths of a month), so that a
  // rebuild from the catalog puts every member where it is.
  const BinKey key = bin_for(completed_tenth_months(req.age_months), req.sex, o);
  const std::string bin = key.name();
  const std::string params = parameters_text(o);
  refuse_if_present(c, req);  // before anything is written
  StoredFace face;
  const Mesh stored = atlas_detail::surface_to_store(c, surface, o, req.source, face);
  const std::string subject_key = stored_subject_key(folder, req);
  StagedSurface staged_surface;
  stage_surface(folder, stored, staged_surface, o.store);
  constexpr int kAttempts = 50;  // each lost race means another merge into the bin landed
  for (int attempt = 1;; ++attempt) {
    refuse_if_present(c, req);
    const BinRow b = read_bin(c, bin);
    if (b.exists && b.parameters != params)
      throw InputError("bin " + bin + " was built with other atlas, registration or feature parameters",
                       ErrorContext(req.source, "", "[atlas]"),
                       "use the preset and config the bin was built with (cranio atlas show prints them)");
    std::optional<Merged> m;
    try {
      m = compute_merge(c, folder, bin, b, stored, o);
    } catch (const InputError&) {
      // A concurrent merge may have replaced the files this one was reading.
      if (attempt < kAttempts && !unchanged(read_bin(c, bin), b)) continue;
      throw;
    }
    const TempFile staged_revision(m->staged);
    Transaction tx(c);          // waits here while another process commits
    refuse_if_present(c, req);  // the same scan may have landed meanwhile
    if (!unchanged(read_bin(c, bin), b)) {
      if (attempt < kAttempts) continue;
      throw ComputationError(
          "bin " + bin + " kept changing while this scan was merged (" + std::to_string(kAttempts) + " attempts)",
          ErrorContext(req.source), "add it again when the other adds are done");
    }
    commit_rows(c, folder, bin, key, params, req, subject_key, stored, staged_surface, *m, o.store);
    crash_point();  // every row written, not committed
    tx.commit();
    crash_point();
    if (b.exists) remove_quietly(fs::path(folder) / b.mesh_file);  // the old revision, now unreferenced
    crash_point();
    AddResult out;
    out.bin = bin;
    out.members = m->atlas.members;
    out.measures = m->measures;
    out.face = face;
    return out;
  }
}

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

CheckReport check_store(const std::string& folder) {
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
  return r;
}

double rebuild_bin(const std::string& folder, const std::string& bin, const AtlasOptions& o) {
  Catalog c(folder, false, true, o.store);
  Transaction tx(c);
  const BinRow b = read_bin(c, bin);
  if (!b.exists)
    throw InputError("bin " + bin + " has no members", ErrorContext(folder, "", "--bin"),
                     "cranio atlas list shows the bins that have members");
  if (b.parameters != parameters_text(o))
    throw InputError("bin " + bin + " was built with other parameters", ErrorContext(folder, "", "[atlas]"),
                     "use the preset and config the bin was built with");
  const std::vector<Mesh> members = read_members(c, folder, bin);
  Atlas atlas;
  std::vector<MergeMeasures> measures;
  std::vector<Similarity> poses;
  for (std::size_t i = 0; i < members.size(); ++i) {
    if (i == 0) {
      atlas = start_atlas(members[i], o);
      MergeMeasures first;
      first.members = 1;
      measures.push_back(first);
    } else {
      measures.push_back(merge_into_atlas(atlas, members[i], o));
    }
    poses.push_back(measures.back().member_pose);
  }
  if (o.spread == AtlasSpread::SecondPass) measure_spread(atlas, members, poses, o);
  store_poses(c, bin, poses);
  double diff = std::numeric_limits<double>::infinity();
  std::error_code ec;
  if (fs::exists(fs::path(folder) / b.mesh_file, ec)) {
    const Mesh previous = read_mesh(fs::path(folder) / b.mesh_file);
    if (previous.V.rows() == atlas.mesh.V.rows()) diff = (previous.V - atlas.mesh.V).rowwise().norm().maxCoeff();
  }
  const auto [mesh_rel, mesh_sha] = write_revision(folder, bin, atlas, b.revision + 1, o.store);
  for (std::size_t i = 0; i < measures.size(); ++i) store_convergence(c, bin, static_cast<int>(i + 1), measures[i]);
  c.stmt("UPDATE bins SET revision = ?, mesh_file = ?, mesh_sha256 = ?, updated = ?, statistic = ? WHERE name = ?")
      .bind(1, b.revision + 1)
      .bind(2, mesh_rel)
      .bind(3, mesh_sha)
      .bind(4, now_utc())
      .bind(5, spread_name(atlas.statistic))
      .bind(6, bin)
      .step();
  tx.commit();
  remove_quietly(fs::path(folder) / b.mesh_file);
  return diff;
}

}  // namespace cranio
