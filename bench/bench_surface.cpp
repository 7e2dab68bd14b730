// CT -> surface benchmarks (issue 3 targets on the 2-core reference machine):
//   end to end, 512x512x300 phantom DICOM series   <= 5 s wall as a process, from DICOM
//                                                  files not in the page cache to the written
//                                                  surface; peak RSS <= 1.5 GiB
//   outer shell on a 1M-face mesh                   <= 2 s
//   decimation 165k -> 16k faces, manifold          <= 0.25 s (against MeshLab: bench_decimate_vs_meshlab)
//   decimation 1M -> 100k faces, manifold           <= 1.5 s
// Run: build/bench/bench_surface   (the end-to-end case runs the cranio
// binary, so its peak RSS is that of `cranio surface` alone).
#include <benchmark/benchmark.h>

#include <cranio/core.h>
#include <cranio/segmentation.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "process_seconds.h"

namespace {
using namespace cranio;
namespace fs = std::filesystem;

// Evicts a folder's files from the page cache (POSIX_FADV_DONTNEED drops
// clean pages; no root needed), so that each run reads the series from disk.
void drop_from_page_cache(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const int fd = ::open(e.path().c_str(), O_RDONLY);
    if (fd < 0) continue;
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
  }
}

// The whole `cranio surface` process, timed from outside: start-up, DICOM
// read, mask, surface and the written PLY.
void EndToEnd512(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "cranio_bench_ct512";
  if (!fs::exists(dir / "ct")) {
    CtPhantomOptions o;
    o.columns = 512;
    o.rows = 512;
    o.slices = 300;
    o.spacing_mm = {0.35, 0.35, 0.5};
    write_dicom_series(ct_phantom(o).hu, (dir / "ct").string());
  }
  nlohmann::json j;
  for (auto _ : state) {
    const std::string cmd = std::string(CRANIO_BINARY) + " surface '" + (dir / "ct").string() + "' -o '" +
                            (dir / "head.ply").string() + "' --json '" + (dir / "summary.json").string() +
                            "' > /dev/null";
    fs::remove(dir / "head.ply");
    drop_from_page_cache(dir / "ct");
    const double wall = bench::process_seconds(cmd);
    if (wall < 0 || !fs::exists(dir / "head.ply")) {
      state.SkipWithError("cranio surface failed");
      return;
    }
    state.SetIterationTime(wall);
    std::ifstream in(dir / "summary.json");
    j = nlohmann::json::parse(in);
  }
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  state.counters["peak_rss_mib"] = static_cast<double>(children.ru_maxrss) / 1024.0;  // the largest child's
  state.counters["faces"] = j["faces"].get<double>();
  state.counters["s_in_process"] = j["seconds"].get<double>();
  for (const auto& s : j["stages"]) state.counters["s_" + s["stage"].get<std::string>()] = s["seconds"].get<double>();
}
BENCHMARK(EndToEnd512)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(2);

// Two concentric spheres (an outer skin over a doubled inner shell), 1M faces.
Mesh doubled_shell() {
  const AnalyticMesh outer = icosphere(80.0, frequency_for_vertices(250000));
  const AnalyticMesh inner = icosphere(74.0, frequency_for_vertices(250000));
  Mesh m;
  m.V.resize(outer.mesh.V.rows() + inner.mesh.V.rows(), 3);
  m.V << outer.mesh.V, inner.mesh.V;
  m.F.resize(outer.mesh.F.rows() + inner.mesh.F.rows(), 3);
  m.F << outer.mesh.F, (inner.mesh.F.array() + static_cast<int>(outer.mesh.V.rows())).matrix();
  return m;
}

void OuterShell1M(benchmark::State& state) {
  const Mesh m = doubled_shell();
  Mesh out;
  for (auto _ : state) out = outer_shell(m);
  state.counters["faces_in"] = static_cast<double>(m.F.rows());
  state.counters["faces_out"] = static_cast<double>(out.F.rows());
}
BENCHMARK(OuterShell1M)->Unit(benchmark::kMillisecond)->Iterations(3);

void Decimate(benchmark::State& state) {
  HeadOptions o;
  o.vertices = static_cast<int>(state.range(0));
  const Mesh m = infant_head(o).mesh;
  DecimationOptions d;
  d.target_vertices = static_cast<int>(state.range(1));
  Mesh out;
  for (auto _ : state) out = decimate_mesh(m, d);
  const MeshInfo info = mesh_info(out);
  state.counters["faces_in"] = static_cast<double>(m.F.rows());
  state.counters["faces_out"] = static_cast<double>(out.F.rows());
  state.counters["non_manifold_edges"] = static_cast<double>(info.non_manifold_edges);
  state.counters["components"] = static_cast<double>(info.components);
}
// The thesis's case: 82782 vertices / 164842 faces -> 8033 vertices / 16000 faces.
BENCHMARK(Decimate)->Args({82782, 8033})->Args({500000, 50000})->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
