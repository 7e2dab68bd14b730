// The atlas stage: normative head models per age/sex bin, built by the
// thesis's streaming average (chapter 4, Algorithm 1) and kept in a store
// on disk (an SQLite catalog plus VTP meshes).
//
// Frames and units: every mesh is in mm. An atlas lives in the frame of its
// first member; later members are registered onto it (rigid CPD by default,
// with scale as in the thesis). SQLite is private to this stage.
#pragma once

#include <cranio/core/error.h>
#include <cranio/core/hash.h>
#include <cranio/core/mesh.h>
#include <cranio/registration.h>
#include <cranio/surface.h>

#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cranio {

// ---------------------------------------------------------------------------
// Merging (pure computation)

enum class AtlasCorrespondence {
  Argmax,        // the member vertex with the largest CPD posterior (thesis: "the vertex mapped to")
  Posterior,     // the posterior-weighted member point
  ClosestPoint,  // the closest point on the registered member surface (default)
};

// Which per-vertex spread the z-scores divide by (docs/atlas.md).
enum class AtlasSpread {
  // Welford over the merges, each member's offset measured against the
  // running mean of its time and weighted by e^(-alpha d): biased low.
  Streaming,
  // After each merge every member is measured again against the new mean,
  // exactly as a patient is (the mean registered onto it, signed distances
  // along the mean's normals); std = sqrt(sum d^2 / (n - 1)). Default.
  SecondPass,
};

// How the store writes (section [atlas.store]). Not a merge parameter: a
// bin's recorded parameters leave it out.
struct StoreOptions {
  // Finished files and the folders they are renamed into are fsynced before
  // the catalog commits to them, and the catalog's commit is synced, so that
  // a committed add survives a power loss. false: scratch stores only.
  bool fsync = true;
  // A writer waits this long (s) for another process's write lock, then
  // gives up with exit 6 (the store is busy).
  double busy_timeout_s = 600.0;
  // A store that new folders and files of are for its owner only (0700,
  // 0600: ""), or for the members of this group as well (2770, 0660). Set
  // when the store is made; later writers follow the store folder's mode.
  std::string group;

  template <class V>
  void visit(V& v) {
    v("fsync", fsync);
    v("busy_timeout_s", busy_timeout_s);
    v("group", group);
  }
};

// [privacy]: where a store's pseudonym key is kept (docs/conventions.md,
// "Pseudonyms").
struct PrivacyOptions {
  // The key file. "": STORE.key beside the store's folder, outside it, so
  // that a copy of the store does not carry its key.
  std::string key_file;

  template <class V>
  void visit(V& v) {
    v("key_file", key_file);
  }
};

// [atlas.quality]: a member is merged only if its registration landed it
// on the mean (docs/atlas.md, "Quality gate"). A member that fails is
// refused with the figures (exit 3); the bin is not changed.
struct AtlasQualityOptions {
  bool enabled = true;
  // Registration RMS at most max_rms_ratio times the median of the bin's
  // earlier registered members, once there are min_history of them, and
  // never above max_rms_mm (members of one bin land at 0.2-5 mm, by how
  // varied the bin is; a member fitted the wrong way round at 12 mm and more).
  double max_rms_ratio = 3.0;
  int min_history = 2;
  double max_rms_mm = 8.0;
  // At least min_overlap of the registered member's points that the mean
  // covers (not beyond its open rim) lie within overlap_distance_mm of it,
  // or within the RMS limit where that is larger.
  double overlap_distance_mm = 4.0;
  double min_overlap = 0.8;
  // Members arrive in LPS by their frame: the registration may turn them
  // only this far (beyond max_rotation_deg the member is in another frame).
  double max_pose_deg = 15.0;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("max_rms_ratio", max_rms_ratio);
    v("min_history", min_history);
    v("max_rms_mm", max_rms_mm);
    v("overlap_distance_mm", overlap_distance_mm);
    v("min_overlap", min_overlap);
    v("max_pose_deg", max_pose_deg);
  }
};

// A patient's measures placed among the bin's members' (the store keeps
// each member's indices and scores; docs/indices.md, "Among the atlas bin").
struct MemberMeasureOptions {
  // A measure is placed when at least this many members give it: a mean and
  // an SD of fewer say nothing.
  int min_members = 3;

  template <class V>
  void visit(V& v) {
    v("min_members", min_members);
  }
};

struct AtlasOptions {
  // theta = exp(-alpha * d) / n, d in mm between the atlas vertex and its
  // match, n the member count including the new one (docs/atlas.md).
  double alpha = 0.1;  // 1/mm
  AtlasCorrespondence correspondence = AtlasCorrespondence::ClosestPoint;
  // [atlas.template_decimation]: the first member, decimated to 10000
  // vertices (target 0: kept whole).
  DecimationOptions template_decimation = decimated_to(10000);
  // [atlas.member_decimation]: later members, and surfaces measured against
  // the atlas, decimated for their registration.
  DecimationOptions member_decimation = decimated_to(10000);
  double std_floor_mm = 0.5;  // z-scores divide by max(std, this)
  AtlasSpread spread = AtlasSpread::SecondPass;
  // Prediction z: d / (std sqrt(1 + 1/n)) is Student-t with n - 1 degrees of
  // freedom for a new subject against n members; it is mapped onto the
  // normal scale (docs/atlas.md). Off: z = d / std.
  bool predictive_z = true;
  // Faces searched around this many nearest member vertices for each
  // closest-point match (closest_point correspondence and deviations).
  int closest_point_candidates = 6;
  // Registration with scale fits every member to the atlas's size, so the
  // atlas would keep its template's size for ever. With this on, the atlas
  // is rescaled after each merge to the running mean size of its members
  // (1 / registration scale, equal weights). The thesis preset keeps it off.
  bool average_size = true;
  // Members must arrive in the atlas's frame (LPS for CT): a registration
  // that has to rotate a member further than this means it is in another
  // frame (RAS, a scanner's own) and it is refused rather than merged.
  double max_rotation_deg = 45.0;
  // Age bins in months (edges, ascending) crossed with sex F and M.
  std::vector<double> age_edges_months{0, 3, 6, 9, 12, 18, 24, 36};

  // The stages a merge runs, each its own config section.
  // [atlas.smoothing], after each merge (thesis 4.5: plain Laplacian).
  // Taubin keeps the size: plain Laplacian shrinks the model a little with
  // every merge.
  SmoothingOptions smoothing{SmoothingMethod::Taubin, 2, 0.1, 0.5, -0.53};
  // [atlas.registration] and [atlas.features] start from [registration]
  // and [features] and override key by key (docs/architecture.md).
  CpdOptions registration{.linear_points = 10000};  // as [registration]: the refinement uses every point
  FeatureOptions features;
  // [atlas.refine]: after the registration, the atlas mean's pose on a
  // surface it is measured against (members, patients) is refined point to
  // plane, so that the measurement does not depend on the scan's pose.
  SurfaceRefineOptions refine;
  StoreOptions store;  // [atlas.store]
  // [atlas.face_cut]: stored surfaces leave out the face below the brow
  // (docs/conventions.md, "Privacy"), unless the store was made with `atlas init
  // --keep-face`. Fixed when the store is made: a store refuses adds under
  // other face-cut parameters.
  FaceCutOptions face_cut;
  // [atlas.face_plane]: the mirror-symmetry plane the face cut's profile is
  // taken in, so that the cut follows the head and not the scan's pose
  // (docs/atlas.md, "Face cut"). Part of the store's face-cut parameters.
  MirrorPlaneOptions face_plane;
  AtlasQualityOptions quality;           // [atlas.quality]
  MemberMeasureOptions member_measures;  // [atlas.member_measures]: not part of a bin's parameters

  // The keys of [atlas] itself; the nested sections are visited by the
  // settings tree.
  template <class V>
  void visit(V& v) {
    v("alpha", alpha);
    v.choice("correspondence", correspondence,
             {{"argmax", AtlasCorrespondence::Argmax},
              {"posterior", AtlasCorrespondence::Posterior},
              {"closest_point", AtlasCorrespondence::ClosestPoint}});
    v("std_floor_mm", std_floor_mm);
    v.choice("spread", spread, {{"streaming", AtlasSpread::Streaming}, {"second_pass", AtlasSpread::SecondPass}});
    v("predictive_z", predictive_z);
    v("closest_point_candidates", closest_point_candidates);
    v("average_size", average_size);
    v("max_rotation_deg", max_rotation_deg);
    v("age_edges_months", age_edges_months);
  }
  template <class S>
  void subsections(S& s) {
    s.section("template_decimation", template_decimation);
    s.section("member_decimation", member_decimation);
    s.section("smoothing", smoothing);
    s.section("refine", refine);
    s.section("store", store);
    s.section("face_cut", face_cut);
    s.section("face_plane", face_plane);
    s.section("quality", quality);
    s.section("member_measures", member_measures);
    s.shared("registration", registration);
    s.shared("features", features);
  }
};

// The atlas of one bin.
//   mesh.V        #V x 3 mean positions, mm (the atlas frame)
//   weight        #V  sum of merge weights per vertex (Welford W)
//   offset_mean   #V  weighted mean of the members' signed normal offsets, mm
//   offset_m2     #V  Welford M2 of those offsets, mm^2
// The streaming statistic is std = sqrt(M2 / W). With the second pass:
//   spread_mm      #V  sqrt(sum d^2 / (c - 1)) over the members' deviations, mm
//   spread_bias_mm #V  mean of those deviations (how far the mean lies from its members), mm
//   spread_count   #V  c, the members that cover the vertex (open scans may not)
// Stored in the VTP as arrays "mean", "std", "count", ...
struct Atlas {
  Mesh mesh;
  int members = 0;
  Eigen::VectorXd weight, offset_mean, offset_m2;
  AtlasSpread statistic = AtlasSpread::Streaming;           // which statistic std_mm() returns
  Eigen::VectorXd spread_mm, spread_bias_mm, spread_count;  // empty unless statistic == SecondPass
  // Features of `mesh` from the last merge (empty until then): the next
  // merge's "before" side of 4.6-4.9, so that each merge computes them once.
  MeshFeatures features;
  // Registration RMS (mm) of the earlier merged members, for the quality
  // gate (AtlasQualityOptions); the store fills it.
  std::vector<double> member_rms;
  // The store's revision this atlas was loaded from, and the SHA-256 of its
  // file (mean and spread in one file, checked against the catalog): a
  // reader's proof that it saw one whole revision. 0 and "": not loaded
  // from a store.
  int revision = 0;
  std::string revision_sha256;
  [[nodiscard]] Eigen::VectorXd std_mm() const;
};

// How a member landed on the mean (AtlasQualityOptions).
struct MemberQuality {
  double rms_mm = 0.0;
  double rms_limit_mm = 0.0;                                            // the limit it was held to
  double bin_median_rms_mm = std::numeric_limits<double>::quiet_NaN();  // NaN: too few earlier members
  double overlap_distance_mm = 0.0;  // the reach of the overlap: overlap_distance_mm or the RMS limit
  double overlap = 0.0;              // share of its points the mean covers within that reach
  double rotation_deg = 0.0;         // of the registration
  bool passed = true;                // by the limits, whether or not the gate is enabled
  std::string failures;              // what failed, with the figures; empty when passed
};

// A member refused by the quality gate: an input error (exit 3) with the
// figures, so that ingest can record them and go on.
class QualityGateError : public InputError {
 public:
  QualityGateError(MemberQuality quality, std::string problem, ErrorContext context, std::string hint)
      : InputError(std::move(problem), std::move(context), std::move(hint)), quality_(std::move(quality)) {}
  [[nodiscard]] const MemberQuality& quality() const { return quality_; }

 private:
  MemberQuality quality_;
};

// A surface with a face whose brow was not found, in a store that cuts
// faces: it is refused (exit 3) rather than stored with its face or cut at
// a guess; ingest records it and goes on.
class FaceCutError : public InputError {
 public:
  using InputError::InputError;
};

// Thesis Table 4.1: the change of the atlas made by one merge (4.6-4.9).
struct MergeMeasures {
  int members = 0;            // after the merge
  double d_coordinate = 0.0;  // mm
  double d_normal = 0.0;      // rad
  double d_mean = 0.0;        // 1/mm
  double d_gaussian = 0.0;    // 1/mm^2
  double registration_rms = 0.0;
  bool registration_converged = false;
  int registration_iterations = 0;
  double seconds = 0.0;               // the whole merge
  double registration_seconds = 0.0;  // of which the registration
  // The member's pose: its frame -> the atlas's frame (the registration's
  // similarity). The second pass starts from it.
  Similarity member_pose;
  MemberQuality quality;
};

// The first member: decimated by [atlas.template_decimation], statistics zeroed.
Atlas start_atlas(const Mesh& first, const AtlasOptions& options = {});

// Registers `member` onto the atlas, updates every atlas vertex by thesis
// 4.3-4.4, smooths, updates the statistics. Costs one registration plus
// O(atlas vertices); earlier members are never touched.
// Throws InputError with role "member" for a surface that is not a head in mm.
MergeMeasures merge_into_atlas(Atlas& atlas, const Mesh& member, const AtlasOptions& options = {});

// Per-vertex deviation of a surface from an atlas, both in the same frame:
// for each atlas vertex, the signed distance along its outward normal to
// the closest point of `surface` (negative: the surface lies inside the
// norm, e.g. flattened) and its z-score. Where the closest point lies on an
// open rim of `surface` (a partial scan, a cap cut at the brow) the surface
// does not cover that atlas vertex: both values are NaN there.
struct AtlasDeviation {
  Eigen::VectorXd signed_distance_mm;  // #atlas V, NaN where not covered
  Eigen::VectorXd z;                   // #atlas V, NaN where not covered
  Eigen::Index uncovered = 0;          // atlas vertices the surface does not cover
};
AtlasDeviation atlas_deviation(const Atlas& atlas, const Mesh& surface, const AtlasOptions& options = {});

// Range of per-vertex values over the covered (non-NaN) vertices; the
// values are NaN and the indices -1 when none is covered.
struct CoveredRange {
  double min = 0.0, max = 0.0, mean = 0.0;
  Eigen::Index argmin = -1, argmax = -1, count = 0;
};
CoveredRange covered_range(const Eigen::VectorXd& values);

// The atlas mean placed on a surface, as for every measurement against the
// atlas: registered onto it ([atlas.registration], rigid with scale by
// default; or from `start`, #atlas V x 3, a registration done already) and
// then refined point to plane ([atlas.refine]). Input: the surface in the
// atlas's frame (LPS), mm. The result keeps the atlas's vertex order.
Atlas place_atlas(const Atlas& atlas, const Mesh& surface, const AtlasOptions& options = {},
                  const MatrixX3d* start = nullptr);

// A surface measured against an atlas the way a patient is:
// atlas_deviation(place_atlas(atlas, surface), surface).
AtlasDeviation measure_against_atlas(const Atlas& atlas, const Mesh& surface, const AtlasOptions& options = {});

// The second pass: every member (all of them, the template included, as
// given to the merges) measured against the current mean as a patient is,
// but placed from its known pose instead of by a new registration:
// poses[i] maps member i into the atlas frame (MergeMeasures::member_pose;
// the template's is the identity). The mean is moved by poses[i]^-1, refined
// point to plane onto the member ([atlas.refine]), and measured; poses[i] is
// updated to the refined pose, so the next pass starts there. Sets
// spread_mm, spread_bias_mm, spread_count and statistic = SecondPass.
void measure_spread(Atlas& atlas, const std::vector<Mesh>& members, std::vector<Similarity>& poses,
                    const AtlasOptions& options = {});

// Atlas <-> VTP-ready mesh with arrays "std", "count", "weight",
// "offset_mean", "offset_m2", with the second pass "spread_bias" (and the
// mean as the points), with the second pass also "spread_count". The
// statistic is kept by the store's catalog.
Mesh atlas_to_mesh(const Atlas& atlas);
Atlas atlas_from_mesh(const Mesh& mesh, int members, AtlasSpread statistic = AtlasSpread::Streaming);
std::string spread_name(AtlasSpread statistic);  // "streaming" | "second_pass"

// ---------------------------------------------------------------------------
// Bins

struct BinKey {
  std::string sex;                         // "F" or "M"
  double age_lo = 0.0, age_hi = 0.0;       // months, [lo, hi)
  [[nodiscard]] std::string name() const;  // e.g. "F_3-6m"
};
// Throws InputError for ages outside the edges or unknown sex.
BinKey bin_for(double age_months, const std::string& sex, const AtlasOptions& options = {});
// Parses a bin name ("F_3-6m"); throws InputError listing valid names.
BinKey parse_bin(const std::string& name, const AtlasOptions& options = {});

// ---------------------------------------------------------------------------
// The store: a folder with catalog.sqlite, bins/, surfaces/.

// One member of a bin as the catalog records it (no identifier).
struct BinMember {
  int position = 0;  // merge order, 1 = the template
  double age_months = std::numeric_limits<double>::quiet_NaN();
  std::string sex;
  std::string added;  // UTC ISO 8601
};

struct BinSummary {
  std::string name;
  int members = 0;
  int revision = 0;
  std::string updated;                     // UTC ISO 8601
  std::string statistic;                   // the spread this revision holds: "streaming" | "second_pass"
  std::vector<MergeMeasures> convergence;  // one row per merge, in merge order
  std::vector<BinMember> roster;           // every member, in merge order
};

// ---------------------------------------------------------------------------
// The ingest ledger (`cranio ingest`), in the store's catalog: every study
// and series seen, keyed by keyed hashes (ledger_key), never by UIDs.

enum class LedgerState { Pending, Added, Skipped, Failed };
std::string ledger_state_name(LedgerState state);  // "pending" | "added" | "skipped" | "failed"

// Seconds per stage of one series (0: not run).
struct StageSeconds {
  double read = 0.0, mask = 0.0, surface = 0.0, cleanup = 0.0, registration = 0.0, merge = 0.0;
  StageSeconds& operator+=(const StageSeconds& o) {
    read += o.read;
    mask += o.mask;
    surface += o.surface;
    cleanup += o.cleanup;
    registration += o.registration;
    merge += o.merge;
    return *this;
  }
};

struct LedgerEntry {
  std::string series_key;  // ledger_key of the sorted SOPInstanceUIDs: the series' content
  std::string study_key;   // ledger_key of the StudyInstanceUID
  bool chosen = false;     // the series ingest takes for its study
  LedgerState state = LedgerState::Pending;
  std::string reason_code;  // skipped/failed: a short code ("localizer", "read_failed", ...)
  std::string reason;       // one line, without paths, UIDs or free text
  std::string bin;          // added (and chosen pending): the bin
  int slices = 0;
  int attempts = 0;  // processing attempts of a chosen series
  StageSeconds seconds;
  std::string updated;  // UTC ISO 8601, set by the store
};

// ---------------------------------------------------------------------------
// Pseudonyms (docs/conventions.md, "Pseudonyms"): subject and ledger keys
// are HMAC-SHA256 under secret keys kept in a key file outside the store,
// so that a copy of the store cannot link a key back to an ID.

struct PseudonymKey {
  std::vector<std::string> keys;  // 32 random bytes each, oldest first: one per rotation
  // A store keyed by salted SHA-256 before `atlas rekey`: its salt. Its keys
  // are the keyed hashes of those salted hashes.
  std::string legacy_salt;
};

// The key file of a store: [privacy] key_file, or STORE.key beside it.
std::string key_file_path(const std::string& store, const PrivacyOptions& privacy);
// The store's key, read from its key file and checked against the store.
// Throws EnvironmentError (exit 6) when the file is missing, unreadable or
// readable by every user; InputError when it is another store's key or the
// store predates keyed pseudonyms (the fix: cranio atlas rekey).
PseudonymKey store_key(const std::string& store, const PrivacyOptions& privacy);
// A fixed, public key for plans made without a store (dry runs): such
// plans are matched against no ledger.
PseudonymKey plan_only_key();
// 64 hex digits: a ledger key of `text` (a study's or series' UIDs).
std::string ledger_key(const PseudonymKey& key, const std::string& text);
// "S-" and 16 hex digits: a subject key of an ID as given (an MRN).
std::string subject_key(const PseudonymKey& key, const std::string& subject);

// `atlas rekey`: a store made before keyed pseudonyms gets a key file (or
// takes the one that exists) and every stored key is replaced by its keyed
// hash; with rotate, a keyed store gets one more key and every stored key
// is hashed again under it. One transaction: a kill leaves the old keys or
// the new ones (the key file is written first; keys it holds beyond the
// store's count are unused until the store commits to them).
struct RekeyResult {
  std::string key_file;
  bool created_key_file = false;
  bool migrated = false;  // the store predated keyed pseudonyms
  int layers = 0;         // keys the store's pseudonyms are hashed under
  int subjects = 0, scans = 0, ledger_rows = 0;
};
RekeyResult rekey_store(const std::string& store, const PrivacyOptions& privacy, bool rotate,
                        const StoreOptions& options = {});

// Inserts or updates rows, in one transaction. An added row is never
// changed again (the store holds its surface).
void record_ledger(const std::string& folder, const std::vector<LedgerEntry>& entries);

// Every row, ordered by study key, then chosen first, then series key.
std::vector<LedgerEntry> read_ledger(const std::string& folder);

struct AddRequest {
  std::string source;        // the input path, for messages
  std::string content_hash;  // SHA-256 of the input (scan identity)
  // Stored as subject_key(key, subject), unless keep_identifiers; empty:
  // derived from the content hash (no key needed).
  std::string subject;
  bool keep_identifiers = false;
  std::optional<PseudonymKey> key;  // the store's key: needed for a subject
  double age_months = std::numeric_limits<double>::quiet_NaN();
  std::string sex;
  std::string software_version;
  // Set by ingest: this ledger row is marked added in the transaction that
  // adds the scan, so that a kill between the two cannot add it twice.
  std::optional<LedgerEntry> ledger;
};

// What happened to the face of an added surface.
struct StoredFace {
  bool cut = false;                                  // the store cuts faces (made without --keep-face)
  bool found = false;                                // a face was found and cut off (face_cut)
  Eigen::Vector3d nasion = Eigen::Vector3d::Zero();  // where the cut was placed, the surface's frame, mm
  double removed_area_mm2 = 0.0;
};

struct AddResult {
  std::string bin;
  int members = 0;
  MergeMeasures measures;  // members == 1: the template, measures zero
  StoredFace face;
};

struct CheckReport {
  bool consistent = true;
  std::vector<std::string> problems;  // one line each
  int orphan_files = 0;               // files no catalog row references (an interrupted update)
  // Store paths (relative; "." the store's folder) that users other than its
  // owner and group can read or enter: each one is a problem.
  std::vector<std::string> open_to_others;
  // The key file: "private", "missing" (the store cannot link new subjects,
  // not a problem of the store's), or why it cannot serve (a problem).
  std::string key_file;
};

// Creates an empty store. Throws InputError if the folder holds a store or
// other files already. Without keep_face, every surface is stored and
// merged without its face (options.face_cut); stores made before faces
// were cut keep them. The store's folders and files are made with its
// access ([atlas.store] group), and its key file is made 0600 (0640 for a
// group store) unless it exists. A path that cannot be made throws
// EnvironmentError (exit 6).
void init_store(const std::string& folder, const AtlasOptions& options = {}, bool keep_face = false,
                const PrivacyOptions& privacy = {});
// A folder inside the store, and the folders between, with the store's
// access (0700, or 2770 for a group store): the spool of PACS retrievals.
void make_store_subfolder(const std::string& store, const std::filesystem::path& relative);
// Whether the store keeps faces, and the face-cut parameters it was made with.
bool store_keeps_face(const std::string& folder);
// The cut a store that cuts faces applies to a surface before it is stored:
// the profile in the surface's own mirror plane ([atlas.face_plane]), the
// cut by [atlas.face_cut] (docs/atlas.md, "Face cut").
FaceCut store_face_cut(const Mesh& surface, const AtlasOptions& options = {});

// Adds one surface to its bin. Serialised across processes (SQLite write
// lock); atomic (new files, then one transaction). Throws InputError for a
// scan already in the store (nothing changes), a wrong store, a bad bin.
AddResult add_to_store(const std::string& folder, const Mesh& surface, const AddRequest& request,
                       const AtlasOptions& options = {});

// Removes what adds killed with -9 left behind: their staged files (of
// processes of this host that no longer run) and revisions their commit
// replaced. Every add does this first; ingest runs at their start too.
// Returns the number of files removed.
int tidy_store(const std::string& folder);

std::vector<BinSummary> list_store(const std::string& folder);
BinSummary show_bin(const std::string& folder, const std::string& bin);
Atlas load_atlas(const std::string& folder, const std::string& bin);
CheckReport check_store(const std::string& folder, const PrivacyOptions& privacy = {});

// The measures of a bin's members (indices, flatness and asymmetry scores),
// kept so that a patient's can be placed among them. The pipeline measures
// (the atlas stage measures no heads); `method` names how (a digest of the
// measuring settings), and rows of another method count as missing.
struct MemberMeasures {
  int position = 0;                      // merge order, 1 = the template
  std::map<std::string, double> values;  // by measure name; one the member does not give is absent
};
// The bin's members' positions and stored surfaces (LPS, mm; without the
// face when the store cuts faces), in merge order, for `positions` (empty:
// every member). Throws InputError for an unknown bin.
std::vector<std::pair<int, Mesh>> read_bin_surfaces(const std::string& folder, const std::string& bin,
                                                    const std::vector<int>& positions = {});
// Every member's measures of this method, in merge order (none in a store
// that has never kept any).
std::vector<MemberMeasures> read_member_measures(const std::string& folder, const std::string& bin,
                                                 const std::string& method);
// Replaces the members' rows, in one transaction. Throws InputError for a
// position the bin does not have; EnvironmentError when the catalog cannot
// be written (a read-only store).
void record_member_measures(const std::string& folder, const std::string& bin, const std::string& method,
                            const std::vector<MemberMeasures>& measures, const StoreOptions& store = {});

// Re-merges the bin's recorded members in their recorded order and stores
// the result as a new revision. Returns the largest vertex difference to the
// previous revision, mm (0 when the store is reproducible).
double rebuild_bin(const std::string& folder, const std::string& bin, const AtlasOptions& options = {});

}  // namespace cranio
