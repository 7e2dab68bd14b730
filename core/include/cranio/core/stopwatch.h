// Wall-clock stage timing for the diagnostics results carry (seconds per
// stage), on the steady clock.
#pragma once

#include <chrono>

namespace cranio {

// Each call returns the seconds since the last call (or construction): one
// stage's wall time; total() the seconds since construction.
class Stopwatch {
 public:
  double operator()() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }
  [[nodiscard]] double total() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
};

}  // namespace cranio
