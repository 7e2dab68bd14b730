// Atlas commands (`cranio atlas ...`).
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/input_frame.h>

namespace cranio {

// ---------------------------------------------------------------------------
// Atlas (`cranio atlas init|add|list|check|show|report|export|rebuild`).
// Each result converts to the command's --json summary (to_json, so that
// `nlohmann::json j = result;` works); the texts are what the command prints.

// `cranio atlas init STORE [--keep-face]`: an empty store made with the
// run's [atlas] face-cut parameters.
struct AtlasInitRun {
  std::string store;
  bool keep_face = false;
  std::string key_file;  // the store's pseudonym key (printed, not in --json)
};
AtlasInitRun run_atlas_init(const std::string& store, bool keep_face, const Run& run);
void to_json(nlohmann::json& j, const AtlasInitRun& r);
std::string atlas_init_text(const AtlasInitRun& r);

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
  int members_measured = 0;   // the bin's members whose indices and scores were measured and kept (the new one)
};
AtlasAddRun run_atlas_add(const AtlasAddRequest& request, const Run& run);
void to_json(nlohmann::json& j, const AtlasAddRun& r);
std::string atlas_add_text(const AtlasAddRun& r);  // one line, two with a face cut

// `cranio atlas list STORE`: every bin with members.
struct AtlasListRun {
  std::vector<BinSummary> bins;
};
AtlasListRun run_atlas_list(const std::string& store, const Run& run);
void to_json(nlohmann::json& j, const AtlasListRun& r);
std::string atlas_list_text(const AtlasListRun& r);  // a table, one row per bin

// `cranio atlas check STORE`: the integrity check. run_atlas_check only
// reads; require_consistent then throws InputError (exit 3) naming the
// first problem, after the command has printed them all.
struct AtlasCheckRun {
  std::string store;
  CheckReport report;
};
AtlasCheckRun run_atlas_check(const std::string& store, const Run& run);
void to_json(nlohmann::json& j, const AtlasCheckRun& r);
std::string atlas_check_text(const AtlasCheckRun& r);
void require_consistent(const AtlasCheckRun& r);

// `cranio atlas rekey STORE [--rotate]`: a store made before keyed
// pseudonyms re-keyed under its key file (made if missing), or, with
// rotate, a keyed store's pseudonyms hashed under one more key
// (docs/conventions.md, "Pseudonyms").
struct AtlasRekeyRun {
  std::string store;
  RekeyResult result;
};
AtlasRekeyRun run_atlas_rekey(const std::string& store, bool rotate, const Run& run);
void to_json(nlohmann::json& j, const AtlasRekeyRun& r);
std::string atlas_rekey_text(const AtlasRekeyRun& r);

// `cranio atlas show STORE --bin B`: the bin's convergence (thesis Table 4.1).
struct AtlasShowRun {
  BinSummary bin;
};
AtlasShowRun run_atlas_show(const std::string& store, const std::string& bin, const Run& run);
void to_json(nlohmann::json& j, const AtlasShowRun& r);
std::string atlas_show_text(const AtlasShowRun& r);

// `cranio atlas export STORE --bin B -o FILE`: the bin's mean with its
// statistics as per-vertex arrays (atlas_to_mesh).
struct AtlasExportRequest {
  std::string store, bin;
  std::filesystem::path output;
};
struct AtlasExportRun {
  std::string bin;
  int members = 0;
  Eigen::Index vertices = 0;
  std::filesystem::path output;
};
AtlasExportRun run_atlas_export(const AtlasExportRequest& request, const Run& run);
void to_json(nlohmann::json& j, const AtlasExportRun& r);
std::string atlas_export_text(const AtlasExportRun& r);

// `cranio atlas rebuild STORE --bin B`: the bin re-merged from its members.
struct AtlasRebuildRun {
  std::string bin;
  double max_difference_mm = 0.0;  // to the previous revision
  int members_measured = 0;        // every member's indices and scores measured again and kept
};
AtlasRebuildRun run_atlas_rebuild(const std::string& store, const std::string& bin, const Run& run);
void to_json(nlohmann::json& j, const AtlasRebuildRun& r);
std::string atlas_rebuild_text(const AtlasRebuildRun& r);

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
void to_json(nlohmann::json& j, const AtlasReportRun& r);  // page file names only

}  // namespace cranio
