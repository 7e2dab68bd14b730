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
// Errors name the file of the point set they blame.
RegistrationResult run_register(const RegisterRequest& request, const Run& run);

}  // namespace cranio
