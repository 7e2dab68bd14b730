// The TOML configuration: parsed, merged over the default preset, checked
// against every section's options, and written back as the recorded config.
#include <cranio/core/config.h>
#include <cranio/core/error.h>
#include <cranio/pipeline.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto in = cranio::fuzz::write_scratch(cranio::fuzz::scratch_dir() / "in.toml", data, size);
  try {
    const cranio::Settings s = cranio::resolve_settings("default", in);
    (void)cranio::to_toml(cranio::to_document(s, "fuzz"));
  } catch (const cranio::Error&) {
  }
  return 0;
}
