// Demo (`cranio demo`).
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/settings.h>

namespace cranio {

// ---------------------------------------------------------------------------
// Demo (`cranio demo`): the main job on generated and bundled data. Result
// lines go to run.output as they are ready; to_json of the result is also
// written to out_dir/summary.json.

// One generated head, as written.
struct DemoHead {
  std::string name, description;
  MeshInfo info;                      // of the head as written
  double cephalic_index_clean = 0.0;  // %, of the clean (closed) head's box
  std::filesystem::path file;
};

// The scan-like head registered back onto the normal one (known pose).
struct DemoRegistration {
  RegistrationResult result;
  double rotation_error_deg = 0.0;
};

// The normal head against the left frontal flattening.
struct DemoComparison {
  double as_a = 0.0, as_b = 0.0;  // anterior asymmetry of each
  double ds_mean_first = 0.0;     // DS of H at the first threshold
};

// One CT phantom through DICOM and CT -> surface, against its analytic skin.
struct DemoPhantom {
  CtSurface surface;
  double mean_abs_distance_mm = 0.0, p99_abs_distance_mm = 0.0;
};

// The demo atlas of the phantoms and the flattened patient against it.
struct DemoAtlas {
  std::string bin;
  int members = 0;
  double patient_min_signed_distance_mm = 0.0, patient_min_z = 0.0;
  // Where the patient lies most inside the mean: head frame (x left, y
  // superior, z anterior), mm; absent when no vertex is covered.
  std::optional<Eigen::Vector3d> patient_most_inside_head_frame_mm;
  std::string patient_report;  // relative to the output folder
};

struct DemoRun {
  std::filesystem::path output;
  std::vector<DemoHead> heads;
  std::optional<DemoRegistration> registration;
  std::optional<DemoComparison> comparison;
  std::vector<DemoPhantom> ct_phantoms;
  std::optional<DemoAtlas> atlas;
  std::optional<MeshInfo> infant_template;  // when the shared data are present
  double seconds = 0.0;
};
void to_json(nlohmann::json& j, const DemoRun& r);  // the summary.json document
DemoRun run_demo(const std::filesystem::path& out_dir, const std::filesystem::path& shared_data, const Run& run);

}  // namespace cranio
