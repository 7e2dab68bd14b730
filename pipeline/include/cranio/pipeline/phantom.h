// CT phantom (`cranio phantom ct`).
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/settings.h>

namespace cranio {

// ---------------------------------------------------------------------------
// CT phantom (`cranio phantom ct`): settings from [synth.ct]

struct PhantomRequest {
  std::filesystem::path output;  // a folder that must not exist yet
  bool reverse_instance_numbers = false;
  bool random_file_names = true;
  PixelEncoding encoding = PixelEncoding::Uncompressed;
};
// The output holds the complete series and truth.json, or nothing.
DicomWriteResult run_phantom_ct(const PhantomRequest& request, const Run& run);

}  // namespace cranio
