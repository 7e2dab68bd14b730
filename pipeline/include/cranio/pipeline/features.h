// Per-vertex features (`cranio features`).
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/input_frame.h>

namespace cranio {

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
  std::string input, output;  // as the request named them (for the text; the summary has no paths)
};
FeaturesRun run_features(const FeaturesRequest& request, const Run& run);
// {"vertices", "frame", "input_units", "area_mm2", "k1", "k2", "H", "K"}: the --json summary.
void to_json(nlohmann::json& j, const FeaturesRun& r);
// The frame line (when not a code) and "in.ply: N vertices, area ..., mean H ... -> out.vtp".
std::string features_text(const FeaturesRun& r);

}  // namespace cranio
