// Inputs and outputs checked before any work, surface files read in mm, the
// config record, and the JSON forms of stage results.
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/io.h>
#include <cranio/pipeline/settings.h>

namespace cranio {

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

}  // namespace cranio
