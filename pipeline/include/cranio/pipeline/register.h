// Registration (`cranio register`).
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/settings.h>

namespace cranio {

// ---------------------------------------------------------------------------
// Registration (`cranio register`)

struct RegisterRequest {
  std::string moving, fixed;
  std::filesystem::path output;
  std::filesystem::path correspondence_csv;  // empty: none
};
struct RegisterRun {
  RegistrationResult registration;  // after the refinement when it ran
  // The rigid pose was refined point to plane onto the fixed surface
  // ([registration.refine]); not for point clouds, affine or nonrigid.
  bool refined = false;
  int refine_iterations = 0;
  double refine_rms_mm = 0.0;  // RMS point-to-plane residual of the refinement
};
// Errors name the file of the point set they blame.
RegisterRun run_register(const RegisterRequest& request, const Run& run);
nlohmann::json to_json(const RegisterRun& run);

}  // namespace cranio
