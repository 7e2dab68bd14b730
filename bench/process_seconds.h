// Wall time of one shell command, for the benchmarks that time cranio (or a
// peer tool) as a whole process, from its input files to its written output;
// with the child's user and system time, minor page faults and peak RSS.
#pragma once

#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <string>

namespace cranio::bench {

struct ProcessTimes {
  bool ok = false;        // the command exited with status 0
  double wall_s = 0.0;    // from start to exit, as the user waits
  double user_s = 0.0;    // CPU time in user mode, all threads of the children
  double system_s = 0.0;  // CPU time in the kernel (page mapping, I/O)
  long minor_faults = 0;  // pages mapped without I/O: large allocations show here
  long peak_rss_mib = 0;  // the largest child's peak resident set
};

namespace detail {
inline double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}
}  // namespace detail

// Runs the command through the shell. The CPU times and faults are the
// difference of RUSAGE_CHILDREN around it, so only this command's children
// count; the peak RSS is the largest child's of the whole benchmark process.
inline ProcessTimes process_times(const std::string& cmd) {
  rusage before{}, after{};
  getrusage(RUSAGE_CHILDREN, &before);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  ProcessTimes p;
  p.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  getrusage(RUSAGE_CHILDREN, &after);
  p.ok = status == 0;
  p.user_s = detail::seconds(after.ru_utime) - detail::seconds(before.ru_utime);
  p.system_s = detail::seconds(after.ru_stime) - detail::seconds(before.ru_stime);
  p.minor_faults = after.ru_minflt - before.ru_minflt;
  p.peak_rss_mib = after.ru_maxrss / 1024;
  return p;
}

// Seconds the command took, or -1 when it failed (non-zero status).
inline double process_seconds(const std::string& cmd) {
  const ProcessTimes p = process_times(cmd);
  return p.ok ? p.wall_s : -1.0;
}

// The last run's user and system time and faults as counters of a Google
// Benchmark state (a template: the MeshLab comparison links no benchmark).
template <class State>
void report_process_times(State& state, const ProcessTimes& p) {
  state.counters["user_s"] = p.user_s;
  state.counters["system_s"] = p.system_s;
  state.counters["minor_faults"] = static_cast<double>(p.minor_faults);
  state.counters["peak_rss_MiB"] = static_cast<double>(p.peak_rss_mib);
}

}  // namespace cranio::bench
