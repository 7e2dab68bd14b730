// Comparison benchmark (issue 5 target on the 2-core reference machine):
//   compare of two 80k-vertex scans decimated to 10k, registration included: <= 10 s
// Run: build/bench/bench_compare
#include <benchmark/benchmark.h>

#include <cranio/compare.h>
#include <cranio/fixtures.h>

namespace {
using namespace cranio;

void Compare80kDecimated10k(benchmark::State& state) {
  HeadOptions o;
  o.vertices = 80000;
  const Mesh a = infant_head(o).mesh;
  o.flatten_region = "left_anterior";
  o.flatten_depth_mm = 4.0;
  o.seed = 2;
  o.random_pose = true;
  o.pose_max_rotation_deg = 20.0;
  const Mesh b = infant_head(o).mesh;
  CompareOptions c;
  c.decimate_vertices = static_cast<int>(state.range(0));
  Comparison cmp;
  for (auto _ : state) cmp = compare_surfaces(a, b, c);
  state.counters["vertices_in"] = static_cast<double>(a.V.rows());
  state.counters["vertices_compared"] = static_cast<double>(cmp.a_head.V.rows());
  state.counters["AS_b"] = cmp.b_scores.AS;
  state.counters["registration_rms_mm"] = cmp.registration.rms;
  // Where the time goes, seconds per stage (both surfaces).
  state.counters["s_registration"] = cmp.seconds.registration;
  state.counters["s_features"] = cmp.seconds.features;
  state.counters["s_indices"] = cmp.seconds.indices;
  state.counters["s_scores"] = cmp.seconds.scores;
  state.counters["s_other"] = cmp.seconds.decimation + cmp.seconds.differences;
}
BENCHMARK(Compare80kDecimated10k)->Arg(10000)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
