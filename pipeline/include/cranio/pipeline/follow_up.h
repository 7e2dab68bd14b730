// Follow-up over visits (`cranio follow-up`): one child's surfaces at
// several ages, their measures on the reference curves, the changes between
// visits and the trend. Part of the pipeline stage (cranio/pipeline.h).
#pragma once

#include <cranio/pipeline/compare.h>

namespace cranio {

struct Visit {
  std::string surface;  // a surface file, or a CT (DICOM folder or volume)
  double age_months = std::numeric_limits<double>::quiet_NaN();
};

struct FollowUpRequest {
  std::vector<Visit> visits;  // any order: they are taken by age
  // A visits file instead: CSV ("surface,age_months" header, one row per
  // visit) or TOML ([[visit]] tables with surface and age_months); relative
  // surface paths are read beside the file.
  std::string visits_file;
  std::string sex;          // F or M
  std::string atlas_store;  // compare each visit with its age bin
  FrameRequest frame;
  bool accept_poor_registration = false;
  std::filesystem::path out_dir;
  bool pdf = false;
  bool keep_identifiers = false;
  // --dicom-out: the follow-up report and the latest visit's findings as
  // DICOM objects in the patient's study (docs/dicom.md).
  ResultsDicomRequest dicom;
};

// One visit's measures, as `compare` gives them for a scan at that age.
struct VisitMeasures {
  double age_months = 0.0;
  std::string surface;  // "sha256:<16 hex>" of the file, or its path with --keep-identifiers
  HeadIndices indices;
  FlatnessScores scores;
  StandardMeasures standards;
  ReferencePlacement ci_reference;
  std::vector<Finding> findings;  // with --atlas: against the visit's bin (its folder visits/visit<N>_vs_atlas)
};

// The change between two visits: `cranio compare` of one visit (a) against
// another (b, registered onto a), in changes/<folder>: each later visit
// against the one before it, and the first (a) against the last.
struct VisitChange {
  int from = 0, to = 0;  // visit numbers, 1 = the first
  std::string folder;
  double changed_area_percent = std::numeric_limits<double>::quiet_NaN();  // DS(H) at t = 0.5, % of a's surface
  double registration_rms_mm = 0.0;
  std::vector<std::string> pictures;  // file names in the folder
};

struct FollowUpRun {
  std::string sex;
  std::vector<VisitMeasures> visits;  // by age
  std::vector<VisitChange> changes;   // consecutive visits, then the first against the last
  // "CVAI 9.1 → 6.0 → 3.2 %: CHOA level 4 → 3 → 2", one line per measure.
  std::vector<std::string> trend;
  std::vector<Finding> latest_findings;                       // the last visit's findings block
  std::vector<std::pair<std::string, std::string>> warnings;  // from the comparisons: frames, quality, pictures
  std::optional<ResultsDicomRun> dicom;                       // with --dicom-out
  Settings settings;
};
void to_json(nlohmann::json& j, const FollowUpRun& r);

// Reads the visits file (when given), then runs every comparison and writes
// report.html, metrics.json (a row per visit) and config.toml into out_dir
// (report.pdf with pdf). Errors name the visit's file.
FollowUpRun run_follow_up(const FollowUpRequest& request, const Run& run);

}  // namespace cranio
