// Mesh I/O and `mesh info` on a 1 M-face mesh (issue target: binary PLY
// read and write under 0.3 s each on the 2-core reference machine); the
// closest-point structure's construction (123k faces, open base) and its
// queries (12k-vertex head with a face), which the atlas's second pass and
// every surface refinement repeat.
//   build/bench/bench_mesh_io [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cranio/core.h>
#include <cranio/core/closest_point.h>
#include <cranio/io.h>
#include <cranio/synth.h>

#include <filesystem>
#include <random>

namespace {
namespace fs = std::filesystem;

// 20 * 224^2 = 1,003,520 faces, 501,762 vertices, with one scalar array.
const cranio::Mesh& big_mesh() {
  static const cranio::Mesh mesh = [] {
    cranio::Mesh m = cranio::icosphere(80.0, 224).mesh;
    m.arrays["H"] = Eigen::VectorXd::Constant(m.V.rows(), 1.0 / 80.0);
    return m;
  }();
  return mesh;
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("cranio-bench-" + std::to_string(::getpid()) + "-" + name);
}

void set_counters(benchmark::State& state, const cranio::Mesh& m, const fs::path& file) {
  state.counters["faces"] = static_cast<double>(m.F.rows());
  if (fs::exists(file)) state.counters["MB"] = static_cast<double>(fs::file_size(file)) / 1e6;
}

template <bool Ascii>
void BM_write_ply(benchmark::State& state) {
  const auto& m = big_mesh();
  const fs::path file = scratch(Ascii ? "w_ascii.ply" : "w.ply");
  for (auto _ : state) cranio::write_mesh(m, file, {.ascii = Ascii});
  set_counters(state, m, file);
  fs::remove(file);
}

template <bool Ascii>
void BM_read_ply(benchmark::State& state) {
  const auto& m = big_mesh();
  const fs::path file = scratch(Ascii ? "r_ascii.ply" : "r.ply");
  cranio::write_mesh(m, file, {.ascii = Ascii});
  for (auto _ : state) benchmark::DoNotOptimize(cranio::read_mesh(file));
  set_counters(state, m, file);
  fs::remove(file);
}

void BM_mesh_info(benchmark::State& state) {
  const auto& m = big_mesh();
  for (auto _ : state) benchmark::DoNotOptimize(cranio::mesh_info(m));
  state.counters["faces"] = static_cast<double>(m.F.rows());
}

// `cranio mesh info file.ply` end to end minus process start: read + measure.
void BM_read_and_mesh_info(benchmark::State& state) {
  const auto& m = big_mesh();
  const fs::path file = scratch("info.ply");
  cranio::write_mesh(m, file);
  for (auto _ : state) benchmark::DoNotOptimize(cranio::mesh_info(cranio::read_mesh(file)));
  set_counters(state, m, file);
  fs::remove(file);
}

void BM_write_vtp(benchmark::State& state) {
  const auto& m = big_mesh();
  const fs::path file = scratch("w.vtp");
  for (auto _ : state) cranio::write_mesh(m, file);
  set_counters(state, m, file);
  fs::remove(file);
}

void BM_read_vtp(benchmark::State& state) {
  const auto& m = big_mesh();
  const fs::path file = scratch("r.vtp");
  cranio::write_mesh(m, file);
  for (auto _ : state) benchmark::DoNotOptimize(cranio::read_mesh(file));
  set_counters(state, m, file);
  fs::remove(file);
}

}  // namespace

void BM_closest_point_build_123k_faces(benchmark::State& state) {
  cranio::HeadOptions o;
  o.vertices = 80000;
  o.open_base = true;
  const cranio::Mesh m = cranio::infant_head(o).mesh;
  for (auto _ : state) benchmark::DoNotOptimize(cranio::ClosestPoint(m, 6));
  state.counters["faces"] = static_cast<double>(m.F.rows());
}

void BM_closest_point_query_12k(benchmark::State& state) {
  cranio::HeadOptions o;
  o.face = true;
  o.vertices = 12000;
  const cranio::Mesh m = cranio::infant_head(o).mesh;
  const cranio::ClosestPoint cp(m, 6);
  std::mt19937 rng(1);
  std::normal_distribution<double> d(0.0, 3.0);
  std::vector<Eigen::Vector3d> q(100000);
  for (auto& p : q)
    p = m.V.row(static_cast<Eigen::Index>(rng() % m.V.rows())).transpose() + Eigen::Vector3d(d(rng), d(rng), d(rng));
  for (auto _ : state)
    for (const auto& p : q) benchmark::DoNotOptimize(cp.nearest(p));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * q.size()));  // queries per second
}

BENCHMARK(BM_write_ply<false>)->Name("write_ply_binary_1M_faces")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_read_ply<false>)->Name("read_ply_binary_1M_faces")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_mesh_info)->Name("mesh_info_1M_faces")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_read_and_mesh_info)->Name("read_ply_and_mesh_info_1M_faces")->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_write_ply<true>)->Name("write_ply_ascii_1M_faces")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_read_ply<true>)->Name("read_ply_ascii_1M_faces")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_write_vtp)->Name("write_vtp_1M_faces")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_read_vtp)->Name("read_vtp_1M_faces")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_closest_point_build_123k_faces)->Name("closest_point_build_123k_faces")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_closest_point_query_12k)->Name("closest_point_100k_queries_12k_head")->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
