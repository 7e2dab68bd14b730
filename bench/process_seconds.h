// Wall time of one shell command, for the benchmarks that time cranio (or a
// peer tool) as a whole process, from its input files to its written output.
#pragma once

#include <chrono>
#include <cstdlib>
#include <string>

namespace cranio::bench {

// Seconds the command took, or -1 when it failed (non-zero status).
inline double process_seconds(const std::string& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return status == 0 ? s : -1.0;
}

}  // namespace cranio::bench
