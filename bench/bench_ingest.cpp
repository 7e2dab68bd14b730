// Archive ingest throughput as a whole process:
//   build/bench/bench_ingest [studies] [workers]   (default 20 and 2)
// A phantom archive of `studies` studies is written first (512 x 512 x 200
// soft-tissue series at 0.4 x 0.4 x 0.8 mm, a bone-kernel series on the same
// grid, a scout and a dose report each), then `cranio ingest --workers N`
// runs on it into a new store. Reported: studies per minute of the ingest
// process (wall clock, from the command to the written store), its peak
// RSS (the workers are threads of one process), its user and system time
// and minor page faults, and the split of time per study from its --json
// summary. Targets: at least 20 studies per minute on 2 cores, a peak RSS of
// at most 2 GiB.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "process_seconds.h"

namespace {
namespace fs = std::filesystem;

struct ProcessRun {
  double seconds = -1.0;
  double peak_rss_mib = 0.0;
  double user_s = 0.0, system_s = 0.0;
  long minor_faults = 0;
};

// Runs the command as a child; wall time and the child's peak RSS.
ProcessRun run(const std::string& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  ProcessRun r;
  if (WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 5))
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_rss_mib = static_cast<double>(usage.ru_maxrss) / 1024.0;
  r.user_s = cranio::bench::detail::seconds(usage.ru_utime);
  r.system_s = cranio::bench::detail::seconds(usage.ru_stime);
  r.minor_faults = usage.ru_minflt;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int studies = argc > 1 ? std::atoi(argv[1]) : 20;
  const int workers = argc > 2 ? std::atoi(argv[2]) : 2;
  const fs::path dir = fs::temp_directory_path() / ("cranio-bench-ingest-" + std::to_string(getpid()));
  fs::create_directories(dir);
  {
    std::ofstream cfg(dir / "bench.toml");
    cfg << "[synth.ct]\ncolumns = 512\nrows = 512\nslices = 200\nspacing_mm = [0.4, 0.4, 0.8]\n"
        << "[synth.archive]\nbone_kernel_spacing_factor = 1.0\nbroken_studies_every = 0\nno_eligible_every = 0\n";
  }
  const std::string bin = CRANIO_BINARY, cfg = "--config '" + (dir / "bench.toml").string() + "' ";
  const ProcessRun gen = run("'" + bin + "' " + cfg + "phantom archive -o '" + (dir / "archive").string() +
                             "' --studies " + std::to_string(studies) + " > /dev/null");
  if (gen.seconds < 0) {
    std::fprintf(stderr, "bench_ingest: writing the archive failed\n");
    return 1;
  }
  std::printf("archive: %d studies written in %.1f s (not timed below)\n", studies, gen.seconds);
  const ProcessRun ing =
      run("'" + bin + "' " + cfg + "--json '" + (dir / "s.json").string() + "' ingest '" + (dir / "archive").string() +
          "' --store '" + (dir / "store").string() + "' --workers " + std::to_string(workers) + " > /dev/null");
  if (ing.seconds < 0) {
    std::fprintf(stderr, "bench_ingest: the ingest failed\n");
    return 1;
  }
  std::ifstream in(dir / "s.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  const int added = s["added"];
  const double per_min = 60.0 * added / ing.seconds;
  std::printf("ingest (process, %d workers): %d studies added in %.1f s = %.2f studies/min (target >= 20)\n", workers,
              added, ing.seconds, per_min);
  std::printf("peak RSS of the process: %.0f MiB (target <= 2048)\n", ing.peak_rss_mib);
  std::printf("user %.1f s, system %.1f s, %ld minor page faults\n", ing.user_s, ing.system_s, ing.minor_faults);
  std::printf("time per study, s (summed over workers):");
  for (const char* k : {"read", "mask", "surface", "cleanup", "register", "merge"})
    std::printf(" %s %.2f", k, s["stage_seconds"][k].get<double>() / std::max(1, added));
  std::printf("\n");
  fs::remove_all(dir);
  return 0;
}
