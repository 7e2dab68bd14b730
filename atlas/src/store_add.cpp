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
#include "store_leftovers.h"
#include "stored_face.h"

namespace cranio {
namespace fs = std::filesystem;
using namespace atlas_detail;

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
  out.tmp.path = fs::path(folder) / "surfaces" / staging_name(".ply");
  write_mesh(surface, out.tmp.path);
  protect_store_file(out.tmp.path, folder);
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
  m.staged = fs::path(folder) / "bins" / bin / staging_name(".vtp");
  make_store_folder(m.staged.parent_path(), folder);
  write_mesh(atlas_to_mesh(m.atlas), m.staged);
  protect_store_file(m.staged, folder);
  durable_step(m.staged, o.store);
  m.revision_sha = sha256_hex(read_file_bytes(m.staged));
  return m;
}

// The subjects table holds no key as given: "S-" and 16 hex digits of an
// HMAC under the store's key (the same person gives the same key in this
// store and an unrelated one elsewhere), or, without a subject, of the
// scan's content hash. --keep-identifiers stores the key as given.
std::string stored_subject_key(const AddRequest& req) {
  if (req.subject.empty()) return "S-" + req.content_hash.substr(0, 12);
  if (req.keep_identifiers) return req.subject;
  if (!req.key)
    throw ComputationError("a subject was given without the store's key", ErrorContext(req.source, "", "--subject"));
  return subject_key(*req.key, req.subject);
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
  remove_add_leftovers(c, folder);  // of adds killed earlier, also when this one is refused
  refuse_if_present(c, req);        // before anything is written
  StoredFace face;
  const Mesh stored = atlas_detail::surface_to_store(c, surface, o, req.source, face);
  const std::string subject_key = stored_subject_key(req);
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

}  // namespace cranio
