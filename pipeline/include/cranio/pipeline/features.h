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
  nlohmann::json summary;
};
FeaturesRun run_features(const FeaturesRequest& request, const Run& run);

}  // namespace cranio
