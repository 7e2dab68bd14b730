// Demo (`cranio demo`).
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/settings.h>

namespace cranio {

// ---------------------------------------------------------------------------
// Demo (`cranio demo`): the main job on generated and bundled data. Result
// lines go to run.output as they are ready; `summary` is also written to
// out_dir/summary.json.
struct DemoRun {
  nlohmann::json summary;
};
DemoRun run_demo(const std::filesystem::path& out_dir, const std::filesystem::path& shared_data, const Run& run);

}  // namespace cranio
