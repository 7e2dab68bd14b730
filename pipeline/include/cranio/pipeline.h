// The pipeline stage: what the commands orchestrate. It chains the stage
// libraries with one settings tree and writes their outputs, so that every
// command can be called (and tested) in process; `app/` only parses flags,
// calls one function here and prints its result (docs/architecture.md).
//
// Frames and units: inputs are read in the frame their request names and
// moved into patient LPS, mm; comparison outputs are in the subject's head
// frame (docs/conventions.md). Heavy libraries stay inside the stages.
#pragma once

#include <cranio/atlas.h>
#include <cranio/clinical_standards.h>
#include <cranio/compare.h>
#include <cranio/core/config.h>
#include <cranio/core/mesh_info.h>
#include <cranio/core/mesh_io.h>
#include <cranio/core/mesh_units.h>
#include <cranio/fixtures.h>
#include <cranio/pacs.h>
#include <cranio/registration.h>
#include <cranio/report.h>
#include <cranio/segmentation.h>
#include <cranio/surface.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cranio {

// ---------------------------------------------------------------------------
// Settings: one tree, one node per config section (configs/*.toml).

// [runtime]: process-wide, applied once by the app at start (apply_runtime).
struct RuntimeOptions {
  int threads = 0;              // OpenMP threads for every parallel stage; 0: all cores
  bool quiet_libraries = true;  // VTK warnings and DCMTK's log off

  template <class V>
  void visit(V& v) {
    v("threads", threads);
    v("quiet_libraries", quiet_libraries);
  }
};

// [demo]: what `cranio demo` generates and runs.
struct DemoOptions {
  int ct_phantoms = 4;                      // CT phantom series written, segmented and merged into a demo atlas
  int heads = 4;                            // number of synthetic heads generated
  int vertices = 20000;                     // approximate vertices per head
  double flatten_depth_mm = 5.0;            // depth of the flattened demo heads and of the patient phantom
  double patient_flatten_width_deg = 45.0;  // half-width of the patient phantom's flattening
  int seed = 7;

  template <class V>
  void visit(V& v) {
    v("ct_phantoms", ct_phantoms);
    v("heads", heads);
    v("vertices", vertices);
    v("flatten_depth_mm", flatten_depth_mm);
    v("patient_flatten_width_deg", patient_flatten_width_deg);
    v("seed", seed);
  }
};

// [ingest]: `cranio ingest` (docs/ingest.md). The series choice is
// [ingest.selection].
struct IngestOptions {
  int workers = 1;  // surface extractions in parallel (--workers)
  // Surfaces extracted ahead of the merges, per worker: bounds the memory
  // while a slow merge holds the queue.
  int lookahead = 2;
  bool retry_failed = false;  // process series that failed in an earlier run again
  // `cranio pacs ingest`: studies retrieved into the spool, then ingested,
  // per batch (bounds the spool's size on disk).
  int pacs_batch_studies = 10;
  // OpenMP threads of each merge (registration and averaging). Their sums
  // are split by thread, so the atlas's bits depend on this count: fixed,
  // a folder ingest, the workflow's merge steps and any machine give
  // identical revisions (0: all cores, which differ at round-off between
  // machines).
  int merge_threads = 2;

  template <class V>
  void visit(V& v) {
    v("workers", workers);
    v("lookahead", lookahead);
    v("retry_failed", retry_failed);
    v("pacs_batch_studies", pacs_batch_studies);
    v("merge_threads", merge_threads);
  }
};

// [fixtures.archive]: `cranio phantom archive`, a PACS-like export of CT
// studies (every study: a scout, a bone and a soft-tissue series, a dose
// report), some files broken and some not DICOM. The image grid of the
// axial series comes from [fixtures.ct]; each study's head is scaled to a
// random age in [min_age_months, max_age_months].
struct ArchivePhantomOptions {
  int studies = 6;
  int seed = 1;
  double min_age_months = 0.0, max_age_months = 36.0;
  std::string sexes = "FM";                 // each study's sex drawn from these letters
  bool dicomdir = false;                    // also write DIR/DICOMDIR
  double bone_kernel_spacing_factor = 0.5;  // the bone series' slices are this much thinner
  int broken_studies_every = 5;             // every n-th study: its soft series truncated (0: none)
  int no_eligible_every = 4;                // every n-th study: only a scout and a dose report (0: none)

  template <class V>
  void visit(V& v) {
    v("studies", studies);
    v("seed", seed);
    v("min_age_months", min_age_months);
    v("max_age_months", max_age_months);
    v("sexes", sexes);
    v("dicomdir", dicomdir);
    v("bone_kernel_spacing_factor", bone_kernel_spacing_factor);
    v("broken_studies_every", broken_studies_every);
    v("no_eligible_every", no_eligible_every);
  }
};

struct Settings {
  RuntimeOptions runtime;
  MeshInfoOptions mesh_info;
  DemoOptions demo;
  CpdOptions registration;  // `cranio register`; the base of [compare.registration], [atlas.registration]
  FeatureOptions features;  // `cranio features`; the base of [compare.features], [atlas.features]
  CompareOptions compare;   // with [compare.registration], [compare.features], [compare.indices]
  AutoFrameOptions frame;   // --input-frame auto
  ReportOptions report;     // with [report.render], [report.heatmap]
  HeadOptions head;         // [fixtures.head]: base head of the generators (demo, phantoms)
  ReadOptions dicom;
  HeadMaskOptions segmentation;
  HeadSurfaceOptions surface;     // [iso_surface], [cleanup], [outer_shell], [smoothing], [decimation]
  HoleFillingOptions fill_holes;  // `cranio mesh fill-holes`; small holes of compared scans
  AtlasOptions atlas;             // with [atlas.smoothing], [atlas.registration], [atlas.features]
  CtPhantomOptions ct_phantom;    // [fixtures.ct]
  IngestOptions ingest;
  SeriesSelectionOptions selection;  // [ingest.selection]
  InputOptions input;                // [input]: surface files' units
  PacsOptions pacs;
  ArchivePhantomOptions archive;  // [fixtures.archive]

  template <class S>
  void subsections(S& s) {
    s.section("runtime", runtime);
    s.section("mesh_info", mesh_info);
    s.section("demo", demo);
    s.section("registration", registration);
    s.section("features", features);
    s.section("compare", compare);
    s.section("frame", frame);
    s.section("report", report);
    s.section("fixtures.head", head);
    s.section("dicom", dicom);
    s.section("segmentation", segmentation);
    s.section("iso_surface", surface.iso);
    s.section("cleanup", surface.cleanup);
    s.section("outer_shell", surface.outer_shell);
    s.section("smoothing", surface.smoothing);
    s.section("decimation", surface.decimation);
    s.section("fill_holes", fill_holes);
    s.section("atlas", atlas);
    s.section("fixtures.ct", ct_phantom);
    s.section("ingest", ingest);
    s.section("ingest.selection", selection);
    s.section("pacs", pacs);
    s.section("fixtures.archive", archive);
    s.section("input", input);
  }
};

// The compiled-in presets (configs/*.toml): name -> TOML text.
const std::map<std::string, std::string>& builtin_presets();

// Defaults <- preset <- config file. Throws ConfigError for unknown
// presets, sections, keys and wrong value types.
Settings resolve_settings(const std::string& preset, const std::optional<std::filesystem::path>& config_file);

// The settings as a config document: every section, every key.
ConfigDocument to_document(const Settings& settings, const std::string& source);
nlohmann::json config_json(const ConfigDocument& doc);  // {section: {key: value}}

// Applies [runtime] to the process (threads, library logging). For the
// app's start only: it changes process-wide state.
void apply_runtime(const RuntimeOptions& runtime);

// ---------------------------------------------------------------------------
// One run of a command: the settings exactly as they will run (flags
// applied) and as they are recorded next to the outputs, where they came
// from, and sinks for progress (diagnostics) and results as they are ready.

using Sink = std::function<void(const std::string& line)>;

struct Run {
  Settings settings;
  std::string source = "preset default";  // e.g. "preset thesis + my.toml + flags --mode"
  Sink progress;                          // may be empty
  Sink output;                            // may be empty
  Sink notice;                            // may be empty; what the user must know although the run goes on

  void info(const std::string& line) const;
  void say(const std::string& line) const;
  void notify(const std::string& line) const;
};

// ---------------------------------------------------------------------------
// Inputs and outputs, checked before any work (fail fast)

// Throws InputError (exit 3) naming `flag` when the input does not exist.
void require_input_path(const std::string& path, const std::string& flag);
// An output file: its extension one of `extensions` (lower case, with the
// dot), its folder existing and writable (EnvironmentError, exit 6, when not
// writable). Empty paths pass.
void require_output_file(const std::filesystem::path& output, const std::string& flag,
                         const std::vector<std::string>& extensions);
// The same for the mesh formats write_mesh writes.
void require_mesh_output(const std::filesystem::path& output, const std::string& flag);
// An output folder: a folder or nothing yet, under a writable folder.
void require_output_folder(const std::filesystem::path& folder, const std::string& flag);

// A surface file read and scaled to mm by [input] units (auto: recognised
// from its size; one line to run.notice when it was not in mm).
struct SurfaceInput {
  Mesh mesh;
  UnitsResult units;
};
SurfaceInput read_surface(const std::string& file, const Run& run, const MeshReadOptions& options = {},
                          const std::string& role = {});
// {"units", "scale_to_mm", "recognised", "across"}.
nlohmann::json units_json(const UnitsResult& units);

// Writes the run's settings as `<output>.config.toml`, or `config.toml`
// inside an output folder. Re-running with `--config` on it reproduces the run.
void record_config(const Run& run, const std::filesystem::path& output);

// ---------------------------------------------------------------------------
// JSON forms of stage results (the --json summaries and metrics.json).

nlohmann::json registration_json(const RegistrationResult& result);
nlohmann::json mesh_info_json(const MeshInfo& info);
std::string mesh_info_text(const MeshInfo& info);  // the `cranio mesh info` report
nlohmann::json merge_measures_json(const MergeMeasures& measures);
nlohmann::json member_quality_json(const MemberQuality& quality);
// {"min", "max", "resampled", "grid_mm", "runs", "source_slices", "gaps_interpolated"} (mm).
nlohmann::json slice_spacing_json(const SliceSpacing& spacing);

// ---------------------------------------------------------------------------
// CT -> outer skin surface (`cranio surface`, `atlas add`, demo)

struct CtSurface {
  HeadSurface surface;
  VolumeRead read;         // the volume is released after masking; geometry and stats stay
  nlohmann::json summary;  // series, thresholds, faces and time per stage, peak memory
  double seconds_mask = 0.0;
};
// `series_uid`: the series to read when the input holds several (empty: the one).
CtSurface ct_to_surface(const std::string& input, const std::string& series_uid, const Run& run);
// The reader's options of a run: [dicom], with [segmentation]'s resample step.
ReadOptions volume_read_options(const Settings& settings);
// The same from a volume read already (ingest reads a chosen series by its
// files); `t0` starts its clock.
CtSurface surface_from_volume(VolumeRead read, const Run& run, std::chrono::steady_clock::time_point t0);

// Peak resident memory of this process so far, MiB.
double peak_rss_mib();

struct SurfaceRequest {
  std::string input;       // DICOM folder or file, or a volume file
  std::string series_uid;  // input selection, not a setting (never recorded)
  std::filesystem::path output;
  bool keep_identifiers = false;  // the summary names the input, series UID and output path
};
// Writes the surface and its config record; summary["output"] is the output
// file's name (its path, the input and the series UID with keep_identifiers).
CtSurface run_surface(const SurfaceRequest& request, const Run& run);

// ---------------------------------------------------------------------------
// Registration (`cranio register`)

struct RegisterRequest {
  std::string moving, fixed;
  std::filesystem::path output;
  std::filesystem::path correspondence_csv;  // empty: none
};
// Errors name the file of the point set they blame.
RegistrationResult run_register(const RegisterRequest& request, const Run& run);

// ---------------------------------------------------------------------------
// Input frames

// The rotation (or reflection) taking coordinates in the frame named by a
// three-letter orientation code into LPS: each letter is the direction the
// +x, +y, +z axes point to (L/R, P/A, S/I), e.g. "LPS" (identity), "RAS",
// "LSA"; case-insensitive. Throws InputError for anything else.
Eigen::Matrix3d orientation_to_lps(const std::string& code);

// How an input was moved into LPS, whatever --input-frame named.
struct InputFrame {
  std::string method;  // "code" (an orientation code), "auto" or "landmarks"
  std::string code;    // the orientation code, upper case ("code" only)
  // x_lps = R x + t. R is a rotation, or a reflection for a left-handed
  // code (RPS, LAS, ...); scale 1.
  Similarity to_lps;
  // "declared" for codes and landmarks; the estimate's for auto.
  std::string confidence = "declared";
  std::optional<FrameEstimate> estimate;   // auto only
  std::optional<LandmarkFrame> landmarks;  // landmarks only
  std::string landmark_coordinates;        // what the landmark file declares (LPS, RAS or empty)
};

// Moves a surface into LPS. `frame`: an orientation code (above), "auto"
// (orientation estimated against the heads `references_lps`, the best
// fitting one used), or "landmarks:FILE"
// (docs/comparison.md, "Landmark frames").
struct PlacedSurface {
  Mesh mesh;  // LPS, mm
  InputFrame frame;
  UnitsResult units;     // what the file was read in ("mm" for a CT)
  bool from_ct = false;  // a CT turned into its skin surface (placed by its headers)
};
PlacedSurface place_in_lps(const Mesh& input, const std::string& frame, const std::vector<Mesh>* references_lps,
                           const AutoFrameOptions& options);
// The automatic frame's references when none is given: the generated head
// of `head` with a face and neck, the same cut below the brow as stored
// surfaces are (face_cut), and the bundled template's vault (a real one),
// for scans of the vault alone.
std::vector<Mesh> default_frame_references(const HeadOptions& head, const FaceCutOptions& cut);
// Throws InputError (exit 3) for an automatic frame of low confidence,
// unless `accept` (--accept-low-confidence). `file` names the input.
void require_confident_frame(const InputFrame& frame, bool accept, const std::string& file);
// What a command was told about its input's frame.
struct FrameRequest {
  std::string frame = "lps";           // --input-frame
  std::string reference;               // auto: LPS reference head file; empty: default_frame_references
  bool accept_low_confidence = false;  // --accept-low-confidence
};
// True when `path` is a CT (a folder, or a file that is not a mesh format).
bool is_ct_input(const std::string& path);
// Throws InputError unless `request` leaves a CT in its headers' LPS.
void require_lps_for_ct(const FrameRequest& request, const std::string& file);
// Reads the surface `file` in [input] units and places it (errors name the
// file); a CT (is_ct_input) is turned into its skin surface and stays in
// its headers' LPS. With auto, the reference heads are made once and kept
// in `reference_cache` when given.
PlacedSurface read_in_lps(const std::string& file, const FrameRequest& request, const Run& run,
                          std::vector<Mesh>* reference_cache = nullptr, const std::string& role = {});
// The same for a surface already read from `file`.
PlacedSurface place_input(const Mesh& input, const std::string& file, const FrameRequest& request, const Run& run,
                          std::vector<Mesh>* reference_cache = nullptr);
nlohmann::json anatomy_json(const AnatomyEvidence& anatomy);
// "; the frame contradicts the head's own anatomy ..." or empty.
std::string anatomy_text(const AnatomyEvidence& anatomy);
nlohmann::json frame_estimate_json(const FrameEstimate& estimate);
// {"method", "confidence", "to_lps": {"rotation", "translation"}, ...}.
nlohmann::json input_frame_json(const InputFrame& frame);
// One line for people: "auto, confidence high (fit median 1.2 mm)".
std::string input_frame_text(const InputFrame& frame);
// "fit median X mm", or that most of the scan lies off the reference.
std::string frame_fit_text(const FrameEstimate& estimate);

// ---------------------------------------------------------------------------
// Mesh tools (`cranio mesh clean|fill-holes|decimate|smooth|outer-shell|crop|
// transform`): one operation each, with the settings of its section
// ([cleanup], [fill_holes], [decimation], [smoothing], [outer_shell]) and
// the command's flags applied. Colours and per-vertex arrays are kept where
// they still hold (docs/mesh-tools.md). Outputs are written atomically.

struct MeshToolRequest {
  std::string input;
  std::filesystem::path output;
  bool ascii = false;                   // PLY and STL output as text
  std::filesystem::path texture_image;  // --texture: a PNG or JPEG for the input's texture coordinates
};
struct MeshToolRun {
  Mesh mesh;  // as written
  // {"operation", "in": {...}, "out": {...}, "report": {...}, "texture",
  // "input_units"}; "texture": "none", "kept", or why it was baked.
  nlohmann::json summary;
};
// Textures: kept by the tools that keep the faces (convert, transform,
// crop, clean, smooth, outer-shell), written as OUT.mtl and OUT.png|jpg
// beside an OBJ output; the others, and other formats, keep the texture
// baked into the vertex colours and say so (docs/mesh-tools.md).
// `cranio mesh info`: the file's measures in mm ([input] units applied).
struct MeshInfoRun {
  MeshInfo info;
  UnitsResult units;
  nlohmann::json summary;  // mesh_info_json plus "input_units"
};
MeshInfoRun run_mesh_info(const std::string& input, const Run& run);
// `cranio mesh convert`: the input in mm (--units), in another format.
MeshToolRun run_mesh_convert(const MeshToolRequest& request, const Run& run);
// Gives `mesh` (with texture coordinates) the image file `image` (PNG or JPEG).
void attach_texture_image(Mesh& mesh, const std::filesystem::path& image);
bool is_obj(const std::filesystem::path& path);
MeshToolRun run_mesh_clean(const MeshToolRequest& request, const Run& run);
MeshToolRun run_mesh_fill_holes(const MeshToolRequest& request, const Run& run);
// [decimation] target_vertices or target_faces (one of them > 0).
MeshToolRun run_mesh_decimate(const MeshToolRequest& request, const Run& run);
MeshToolRun run_mesh_smooth(const MeshToolRequest& request, const Run& run);
MeshToolRun run_mesh_outer_shell(const MeshToolRequest& request, const Run& run);

// The part above a plane: given as a point and a normal (the kept side is
// the one the normal points to), or fitted through landmarks (least
// squares; `names` empty: all of the file's), its normal then turned
// towards the file's +z (superior in LPS and RAS), or away with keep_below.
struct MeshCropRequest {
  MeshToolRequest io;
  std::optional<Eigen::Vector3d> point, normal;
  std::string landmarks;
  std::vector<std::string> names;
  bool keep_below = false;
};
MeshToolRun run_mesh_crop(const MeshCropRequest& request, const Run& run);

// A 4x4 affine matrix (16 numbers, row-major, inline or in a file), or any
// frame --input-frame accepts (code, landmarks:FILE, auto): the mesh is then
// written in LPS. Normals arrays turn with the mesh; a mirror flips faces.
struct MeshTransformRequest {
  MeshToolRequest io;
  std::string matrix;
  FrameRequest frame;  // used when matrix is empty
};
MeshToolRun run_mesh_transform(const MeshTransformRequest& request, const Run& run);

// ---------------------------------------------------------------------------
// Features (`cranio features`)

struct FeaturesRequest {
  std::string input;
  FrameRequest frame;                 // the outputs are in LPS
  std::filesystem::path output, csv;  // csv empty: none
};
struct FeaturesRun {
  InputFrame frame;
  UnitsResult units;
  Mesh mesh;  // with the features attached and c(H) as colours
  MeshFeatures features;
  nlohmann::json summary;
};
FeaturesRun run_features(const FeaturesRequest& request, const Run& run);

// ---------------------------------------------------------------------------
// Comparison (`cranio compare`): thesis chapter 3 plus its outputs.

struct CompareRequest {
  std::string a;            // pre-surgery or subject surface
  std::string b;            // post-surgery or reference surface; empty with an atlas
  std::string atlas_store;  // compare against this store's bin mean instead of b
  std::string bin;          // the bin; empty: from age and sex
  double age_months = std::numeric_limits<double>::quiet_NaN();
  std::string sex;
  std::string input_frame = "lps";        // an orientation code (lps, ras, lsa, ...), auto or landmarks:FILE
  std::string reference;                  // LPS reference head for auto; empty: the generated infant head
  bool accept_low_confidence = false;     // go on when the automatic frame's confidence is low
  bool accept_poor_registration = false;  // go on when b did not land on a ([compare.quality]); the report says so
  std::filesystem::path out_dir;
  bool pdf = false;               // also report.pdf, printed by headless Chromium ([report.pdf])
  bool keep_identifiers = false;  // the input file names in the report (default: "scan a", "scan b")
};

// Scan a's measures on the standards clinics read them against
// (docs/indices.md): CVAI and its CHOA level, CVA, the cephalic index's
// class, head circumference on the WHO standard. NaN / 0 / empty where the
// surface gives no such index.
struct StandardMeasures {
  double cvai_percent = std::numeric_limits<double>::quiet_NaN();
  int choa_level = 0;                                        // 1-5; 0: no CVAI
  double cva_mm = std::numeric_limits<double>::quiet_NaN();  // |diagonal difference|
  double cephalic_index = std::numeric_limits<double>::quiet_NaN();
  std::string cephalic_index_class;
  StandardPlacement head_circumference_who;  // cm
};
StandardMeasures standard_measures(const HeadIndices& indices, double age_months, const std::string& sex);
nlohmann::json standard_measures_json(const StandardMeasures& measures);
// One line: "CVAI 7.4 % (CHOA level 3: ...), CVA 9.1 mm; CI 84.0 (...); HC ...".
std::string standard_measures_text(const StandardMeasures& measures);

// The deviation of a scan from an atlas bin's mean, on the atlas's vertices.
struct AtlasComparison {
  std::string bin;
  int members = 0;
  Atlas moved;  // the atlas mean moved onto the scan (its vertex order kept)
  AtlasDeviation deviation;
};

struct CompareRun {
  Comparison comparison;
  std::optional<AtlasComparison> atlas;
  std::map<std::string, InputFrame> frames;  // "a", "b" (b absent with an atlas)
  std::map<std::string, UnitsResult> units;  // what each input file was read in
  // Scan a's texture (a textured capture), for the report's "as
  // photographed" colouring; a's per-vertex uv is its array kTextureUvArray.
  Texture a_texture;
  // Scan a's cephalic index on the reference curve for --age-months and
  // --sex (not placed, with the reason, when either is unknown).
  ReferencePlacement ci_reference;
  StandardMeasures standards;         // scan a's
  std::vector<std::string> pictures;  // file names in out_dir
  std::string pictures_skipped;       // why, when no picture was drawn
  nlohmann::json metrics;             // as written to metrics.json
};

// The per-vertex (u, v) array a textured scan carries through the comparison.
inline constexpr const char* kTextureUvArray = "texture_uv";

// Reads, places, compares and writes every output of a comparison:
// a_features.vtp, b_features.vtp, a_/b_/dc_{k1,k2,H,K}.ply, per_vertex.csv,
// histogram PNGs, renderings, metrics.json, report.html and config.toml.
// Errors name the file of the surface they blame.
CompareRun run_compare(const CompareRequest& request, const Run& run);

// The scan `a_head` against an atlas whose mean became `b_head` by the
// comparison's registration (b_head keeps the atlas's vertex order).
AtlasComparison compare_with_atlas(const Atlas& atlas, const std::string& bin, const Comparison& comparison,
                                   const AtlasOptions& options);

// ---------------------------------------------------------------------------
// Atlas (`cranio atlas add`, `cranio ingest` later)

struct AtlasAddRequest {
  std::string store;
  std::string input;  // a surface mesh, or a CT (DICOM folder or file, volume file)
  double age_months = std::numeric_limits<double>::quiet_NaN();  // NaN: from DICOM
  std::string sex;                                               // empty: from DICOM
  std::string subject;                                           // pseudonymous key
  std::string series_uid;                                        // input selection
  FrameRequest frame;             // a surface's frame; a CT is placed by its headers (LPS only)
  bool keep_identifiers = false;  // store --subject as given, not as the store's keyed hash
};
struct AtlasAddRun {
  AddResult result;
  InputFrame frame;
  Eigen::Index vertices = 0;  // of the added surface
};
AtlasAddRun run_atlas_add(const AtlasAddRequest& request, const Run& run);

// A scan's identity in the store: SHA-256 over the contents of its files
// (a DICOM series: each file's hash in slice order; otherwise the file).
std::string scan_content_hash(const std::string& input, const VolumeRead* read);

// `cranio atlas report STORE [--bin B] -o DIR`: one self-contained page per
// bin, DIR/atlas_<bin>.html: members by age and sex, the mean with its
// spread in 3D, and the convergence of thesis Table 4.1 (4.6-4.9) against
// the member count; with pdf, DIR/atlas_<bin>.pdf as well.
struct AtlasReportRequest {
  std::string store;
  std::string bin;  // empty: every bin with members
  std::filesystem::path out_dir;
  bool pdf = false;
};
struct AtlasReportRun {
  std::vector<std::string> bins;
  std::vector<std::filesystem::path> pages;  // and PDFs, in bin order
};
AtlasReportRun run_atlas_report(const AtlasReportRequest& request, const Run& run);

// ---------------------------------------------------------------------------
// CT phantom (`cranio phantom ct`): settings from [fixtures.ct]

struct PhantomRequest {
  std::filesystem::path output;  // a folder that must not exist yet
  bool reverse_instance_numbers = false;
  bool random_file_names = true;
  PixelEncoding encoding = PixelEncoding::Uncompressed;
};
// The output holds the complete series and truth.json, or nothing.
DicomWriteResult run_phantom_ct(const PhantomRequest& request, const Run& run);

// ---------------------------------------------------------------------------
// Demo (`cranio demo`): the main job on generated and bundled data. Result
// lines go to run.output as they are ready; `summary` is also written to
// out_dir/summary.json.
struct DemoRun {
  nlohmann::json summary;
};
DemoRun run_demo(const std::filesystem::path& out_dir, const std::filesystem::path& shared_data, const Run& run);

}  // namespace cranio
