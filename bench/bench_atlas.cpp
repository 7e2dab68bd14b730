// Atlas benchmarks (issue 6 targets on the 2-core reference machine):
//   adding the 30th surface to a 10k-vertex atlas     <= 3 s
//   building a 30-member bin from surfaces            <= 60 s
//   StoreAddFsync: the cost of [atlas.store] fsync (reported, no target)
//   StoreAdd30thProcess: `cranio atlas add` of the 30th surface as a process,
//     from its PLY file (read, content hash, registration, merge, store) to
//     the committed revision (issue 20: atlas add timed with its hashing)
// Members are generated heads of 20k vertices with their own shape and pose.
// Run: build/bench/bench_atlas
#include <benchmark/benchmark.h>

#include <cranio/atlas.h>
#include <cranio/io/mesh_io.h>
#include <cranio/synth.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "process_seconds.h"

namespace {
using namespace cranio;

std::vector<Mesh> members(int n) {
  std::vector<Mesh> out;
  for (int i = 0; i < n; ++i) {
    HeadOptions o;
    o.vertices = 20000;
    o.seed = i + 1;
    o.length_mm = 130.0 + 0.4 * i;
    o.width_mm = 110.0 + 0.25 * (i % 7);
    o.egg = 0.05 + 0.002 * i;
    o.random_pose = true;
    o.pose_max_rotation_deg = 20.0;
    out.push_back(infant_head(o).mesh);
  }
  return out;
}

void Build30(benchmark::State& state) {
  const std::vector<Mesh> m = members(30);
  double last = 0.0;
  for (auto _ : state) {
    Atlas a = start_atlas(m[0]);
    for (std::size_t i = 1; i < m.size(); ++i) last = merge_into_atlas(a, m[i]).seconds;
    state.counters["atlas_vertices"] = static_cast<double>(a.mesh.V.rows());
  }
  state.counters["add_30th_s"] = last;
}
BENCHMARK(Build30)->Unit(benchmark::kSecond)->Iterations(1);

// The 30th add alone, through the store (catalog, files, transaction).
void StoreAdd30th(benchmark::State& state) {
  const std::vector<Mesh> m = members(30);
  const std::string dir = (std::filesystem::temp_directory_path() / "cranio_bench_atlas").string();
  std::filesystem::remove_all(dir);
  init_store(dir);
  for (std::size_t i = 0; i + 1 < m.size(); ++i) {
    AddRequest r;
    r.content_hash = "bench-" + std::to_string(i);
    r.age_months = 4;
    r.sex = "F";
    add_to_store(dir, m[i], r);
  }
  for (auto _ : state) {
    AddRequest r;
    r.content_hash = "bench-29";
    r.age_months = 4;
    r.sex = "F";
    const auto t0 = std::chrono::steady_clock::now();
    const AddResult res = add_to_store(dir, m.back(), r);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    state.counters["members"] = res.members;
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(StoreAdd30th)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

// The 30th add as the user runs it: `cranio atlas add STORE head.ply`, timed
// from outside. The first 29 go in in-process (their hashes are labels);
// the 30th's hash is the process's own, of its file.
void StoreAdd30thProcess(benchmark::State& state) {
  namespace fs = std::filesystem;
  const std::vector<Mesh> m = members(30);
  const fs::path dir = fs::temp_directory_path() / "cranio_bench_atlas_process";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path store = dir / "store", file = dir / "member30.ply";
  write_mesh(m.back(), file);
  const std::string cmd = std::string(CRANIO_BINARY) + " atlas add '" + store.string() + "' '" + file.string() +
                          "' --age-months 4 --sex F > /dev/null";
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(store);
    init_store(store.string());
    for (std::size_t i = 0; i + 1 < m.size(); ++i) {
      AddRequest r;
      r.content_hash = "bench-" + std::to_string(i);
      r.age_months = 4;
      r.sex = "F";
      add_to_store(store.string(), m[i], r);
    }
    state.ResumeTiming();
    const double s = bench::process_seconds(cmd);
    if (s < 0) {
      state.SkipWithError("cranio atlas add failed");
      break;
    }
    state.SetIterationTime(s);
  }
  // Read back: the process's revision holds all 30.
  int members_after = 0;
  for (const BinSummary& b : list_store(store.string())) members_after += b.members;
  if (members_after != 30) state.SkipWithError("the store does not hold 30 members after the add");
  state.counters["members"] = members_after;
  state.counters["file_MB"] = static_cast<double>(fs::file_size(file)) / 1e6;
  fs::remove_all(dir);
}
BENCHMARK(StoreAdd30thProcess)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);

// The cost of durability: the same 4th add with [atlas.store] fsync off (0)
// and on (1), through the store. Members as above; the difference is the
// files' and folders' fsyncs and SQLite's synced commit.
void StoreAddFsync(benchmark::State& state) {
  const std::vector<Mesh> m = members(4);
  AtlasOptions o;
  o.store.fsync = state.range(0) != 0;
  const std::string dir = (std::filesystem::temp_directory_path() / "cranio_bench_fsync").string();
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    init_store(dir, o);
    for (std::size_t i = 0; i + 1 < m.size(); ++i) {
      AddRequest r;
      r.content_hash = "bench-" + std::to_string(i);
      r.age_months = 4;
      r.sex = "F";
      add_to_store(dir, m[i], r, o);
    }
    AddRequest r;
    r.content_hash = "bench-last";
    r.age_months = 4;
    r.sex = "F";
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    (void)add_to_store(dir, m.back(), r, o);
    state.SetIterationTime(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(StoreAddFsync)->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
