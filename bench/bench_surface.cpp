// CT -> surface benchmarks on the 2-core reference machine:
//   end to end, 512x512x300 DICOM series          as a process, from DICOM files not in the
//                                                 page cache to the written surface: <= 4 s
//                                                 and 1.2 GiB, for the generator's infant
//                                                 head and for a head that fills the field
//                                                 of view (EndToEnd512FullFov)
//   outer shell on a 1M-face mesh                  <= 2 s
//   decimation 165k -> 16k faces, manifold         <= 0.25 s (against MeshLab: bench_decimate_vs_meshlab)
//   decimation 1M -> 100k faces, manifold          <= 1.5 s
// Run: build/bench/bench_surface   (the end-to-end case runs the cranio
// binary, so its peak RSS is that of `cranio surface` alone).
#include <benchmark/benchmark.h>

#include <cranio/core.h>
#include <cranio/segmentation.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

#include <fcntl.h>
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
// One 512 x 512 x 300 phantom series at 0.35 x 0.35 x 0.5 mm, written once
// into a temporary folder named `name`.
fs::path ct512_series(const std::string& name, const CtPhantomOptions& head) {
  const fs::path dir = fs::temp_directory_path() / name;
  if (!fs::exists(dir / "ct")) {
    CtPhantomOptions o = head;
    o.columns = 512;
    o.rows = 512;
    o.slices = 300;
    o.spacing_mm = {0.35, 0.35, 0.5};
    write_dicom_series(ct_phantom(o).hu, (dir / "ct").string());
  }
  return dir;
}

// `cranio surface` on the series, timed from outside with the series out of
// the page cache; the stages from its --json summary.
void time_surface_process(benchmark::State& state, const fs::path& dir) {
  nlohmann::json j;
  bench::ProcessTimes p;
  for (auto _ : state) {
    const std::string cmd = std::string(CRANIO_BINARY) + " surface '" + (dir / "ct").string() + "' -o '" +
                            (dir / "head.ply").string() + "' --json '" + (dir / "summary.json").string() +
                            "' > /dev/null";
    fs::remove(dir / "head.ply");
    drop_from_page_cache(dir / "ct");
    p = bench::process_times(cmd);
    if (!p.ok || !fs::exists(dir / "head.ply")) {
      state.SkipWithError("cranio surface failed");
      return;
    }
    state.SetIterationTime(p.wall_s);
    std::ifstream in(dir / "summary.json");
    j = nlohmann::json::parse(in);
  }
  bench::report_process_times(state, p);
  state.counters["faces"] = j["faces"].get<double>();
  state.counters["s_in_process"] = j["seconds"].get<double>();
  for (const auto& s : j["stages"]) state.counters["s_" + s["stage"].get<std::string>()] = s["seconds"].get<double>();
}

// The generator's infant head (140 x 115 x 120 mm) with table, noise, ear
// canals and nasal airway: it fills 78 % of the 179 mm field of view.
void EndToEnd512(benchmark::State& state) {
  time_surface_process(state, ct512_series("cranio_bench_ct512", CtPhantomOptions{}));
}
BENCHMARK(EndToEnd512)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(2);

// A head that fills the field of view, as an adult or a large child's CT
// does: 172 x 150 x 135 mm in the 179 x 179 x 150 mm grid, the table behind
// it cut by the grid's edge, open ear canals, and noise of 30 HU (a low-dose
// soft-tissue kernel). Its skin has about 1.4 times the area of the infant's.
void EndToEnd512FullFov(benchmark::State& state) {
  CtPhantomOptions o;
  o.head_length_mm = 172.0;
  o.head_width_mm = 150.0;
  o.head_height_mm = 135.0;
  o.neck_radius_mm = 55.0;
  o.noise_hu = 30.0;
  o.table_gap_mm = 3.0;
  time_surface_process(state, ct512_series("cranio_bench_ct512_full_fov", o));
}
BENCHMARK(EndToEnd512FullFov)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(2);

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
