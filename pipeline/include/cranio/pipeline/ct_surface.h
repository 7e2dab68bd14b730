// CT -> outer skin surface (`cranio surface`, `atlas add`, ingest, demo).
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/settings.h>

namespace cranio {

// ---------------------------------------------------------------------------
// CT -> outer skin surface (`cranio surface`, `atlas add`, demo)

struct CtSurface {
  HeadSurface surface;
  VolumeRead read;                       // the volume's voxels are released after masking; geometry and stats stay
  HeadMask mask;                         // thresholds, counts and times; its cropped volume and mask are released
  std::vector<double> closing_radii_mm;  // the structuring element asked for ([segmentation])
  bool cavities_filled = false;          // [segmentation] fill_cavities ran
  double seconds_mask = 0.0;
  double seconds = 0.0;       // from the start of the read to the surface
  double peak_rss_mib = 0.0;  // of the process, when the surface was done
  // Set by run_surface: the output file's name, or with keep_identifiers its
  // path, with the input and the series UID.
  std::string output, input, series_uid;
};
// Series (by key, not UID), thresholds, mask, clean-up, faces and time per
// stage, peak memory: the `cranio surface --json` summary.
void to_json(nlohmann::json& j, const CtSurface& surface);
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
// `cranio surface`'s line: input, size, time and peak memory, output.
std::string surface_text(const CtSurface& surface, const SurfaceRequest& request);

}  // namespace cranio
