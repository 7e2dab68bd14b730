// The settings tree (one node per config section) and one run of a command.
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/atlas.h>
#include <cranio/clinical_standards.h>
#include <cranio/compare.h>
#include <cranio/core/config.h>
#include <cranio/core/mesh_info.h>
#include <cranio/core/mesh_units.h>
#include <cranio/dicom_results.h>
#include <cranio/io/mesh_io.h>
#include <cranio/pacs.h>
#include <cranio/registration.h>
#include <cranio/report.h>
#include <cranio/segmentation.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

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
  // Freed memory stays with the process for the next stage (glibc's malloc
  // neither maps large blocks on their own nor trims the heap): the CT
  // chain's volumes then reuse mapped pages instead of faulting in new ones
  // (docs/performance.md). The peak RSS is unchanged or a little higher.
  bool keep_freed_memory = true;

  template <class V>
  void visit(V& v) {
    v("threads", threads);
    v("quiet_libraries", quiet_libraries);
    v("keep_freed_memory", keep_freed_memory);
  }
};

// [compare.outputs]: which files a comparison writes beside metrics.json,
// report.html (and report.pdf) and its pictures (docs/report.md, "Files").
struct CompareOutputOptions {
  // false: a_features.vtp (scan a with every feature and map) and, with an
  // atlas, atlas_deviation.vtp. true (--outputs all): also b_features.vtp,
  // the per-map coloured PLYs for MeshLab, per_vertex.csv and atlas_z.ply.
  bool all = false;
  // The VTPs' per-vertex maps as 32-bit floats (7 significant digits; half
  // the size); false: doubles. Vertex positions stay double.
  bool float_maps = true;

  template <class V>
  void visit(V& v) {
    v("all", all);
    v("float_maps", float_maps);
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

// [synth.archive]: `cranio phantom archive`, a PACS-like export of CT
// studies (every study: a scout, a bone and a soft-tissue series, a dose
// report), some files broken and some not DICOM. The image grid of the
// axial series comes from [synth.ct]; each study's head is scaled to a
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
  // `cranio register`; the base of [compare.registration], [atlas.registration].
  // Rigid fits on 10k-point subsets (docs/registration.md, "Subsets").
  CpdOptions registration{.linear_points = 10000};
  // [registration.refine]: `cranio register` refines a rigid pose point to
  // plane onto the fixed surface when it has faces (0 iterations: off).
  SurfaceRefineOptions registration_refine;
  FeatureOptions features;               // `cranio features`; the base of [compare.features], [atlas.features]
  CompareOptions compare;                // with [compare.registration], [compare.features], [compare.indices]
  CompareOutputOptions compare_outputs;  // [compare.outputs]
  AutoFrameOptions frame;                // --input-frame auto
  ReportOptions report;                  // with [report.render], [report.heatmap]
  HeadOptions head;                      // [synth.head]: base head of the generators (demo, phantoms)
  ReadOptions dicom;
  DicomOutputOptions dicom_output;  // [dicom.output]: the results as DICOM objects (--dicom-out)
  HeadMaskOptions segmentation;
  HeadSurfaceOptions surface;     // [iso_surface], [cleanup], [outer_shell], [smoothing], [decimation]
  HoleFillingOptions fill_holes;  // `cranio mesh fill-holes`; small holes of compared scans
  AtlasOptions atlas;             // with [atlas.smoothing], [atlas.registration], [atlas.features]
  CtPhantomOptions ct_phantom;    // [synth.ct]
  IngestOptions ingest;
  SeriesSelectionOptions selection;  // [ingest.selection]
  // [ingest.working_grid]: the grid ingest extracts its surfaces on.
  WorkingGridOptions ingest_working_grid{.spacing_mm = 0.8};
  InputOptions input;  // [input]: surface files' units
  PacsOptions pacs;
  PrivacyOptions privacy;         // [privacy]: the store's pseudonym key file
  ArchivePhantomOptions archive;  // [synth.archive]

  template <class S>
  void subsections(S& s) {
    s.section("runtime", runtime);
    s.section("mesh_info", mesh_info);
    s.section("demo", demo);
    s.section("registration", registration);
    s.section("registration.refine", registration_refine);
    s.section("features", features);
    s.section("compare", compare);
    s.section("compare.outputs", compare_outputs);
    s.section("frame", frame);
    s.section("report", report);
    s.section("synth.head", head);
    s.section("dicom", dicom);
    s.section("dicom.output", dicom_output);
    s.section("segmentation", segmentation);
    s.section("iso_surface", surface.iso);
    s.section("cleanup", surface.cleanup);
    s.section("outer_shell", surface.outer_shell);
    s.section("smoothing", surface.smoothing);
    s.section("decimation", surface.decimation);
    s.section("fill_holes", fill_holes);
    s.section("atlas", atlas);
    s.section("synth.ct", ct_phantom);
    s.section("ingest", ingest);
    s.section("ingest.selection", selection);
    s.section("ingest.working_grid", ingest_working_grid);
    s.section("pacs", pacs);
    s.section("privacy", privacy);
    s.section("synth.archive", archive);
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

}  // namespace cranio
