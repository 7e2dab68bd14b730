// Comparison benchmarks on the 2-core reference machine, registration
// included (compare_surfaces in process; the pictures and report are not
// part of it):
//   two 80k-vertex scans decimated to 10k: <= 10 s;
//   80k against 80k at full resolution: <= 6 s, once with the
//   same sampling on both sides (a surface and its own edited copy) and
//   once with different samplings (80k against 88k, as two scans are);
//   the automatic frame of a 12k scan with a face, turned 150 degrees
//   about an oblique axis, against the three default references: <= 2 s,
//   the references' construction timed beside it.
// Accuracy beside each time: b is a's head flattened and posed at random,
// so the registration's truth is the inverse of that pose.
// CompareRealHeads100kProcess: `cranio compare --pdf` as a process on the
// real MRI skin (bench/real_cases.h) at 100k vertices against the same skin
// resampled to 110k and turned 10 degrees: report.html, the pictures and
// report.pdf included (target <= 6 s); its summary's step seconds beside.
// Run: build/bench/bench_compare
#include <benchmark/benchmark.h>

#include <cranio/compare.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <numbers>

#include <nlohmann/json.hpp>

#include <fstream>

#include "../tests/registration_cases.h"
#include "process_seconds.h"
#include "real_cases.h"

namespace {
using namespace cranio;

void run_compare(benchmark::State& state, int b_vertices, int decimate) {
  HeadOptions o;
  o.vertices = 80000;
  const Mesh a = infant_head(o).mesh;
  o.vertices = b_vertices;
  o.flatten_region = "left_anterior";
  o.flatten_depth_mm = 4.0;
  o.seed = 2;
  o.random_pose = true;
  o.pose_max_rotation_deg = 20.0;
  const HeadResult b = infant_head(o);
  CompareOptions c;
  c.decimation.target_vertices = decimate;
  Comparison cmp;
  for (auto _ : state) cmp = compare_surfaces(a, b.mesh, c);
  state.counters["vertices_a"] = static_cast<double>(a.V.rows());
  state.counters["vertices_b"] = static_cast<double>(b.mesh.V.rows());
  state.counters["vertices_compared"] = static_cast<double>(cmp.a_head.V.rows());
  state.counters["AS_b"] = cmp.b_scores.AS;
  state.counters["registration_rms_mm"] = cmp.registration.rms;
  state.counters["rot_err_deg"] = test::rotation_error_deg(cmp.registration.similarity.R, b.pose.inverse().R);
  if (decimate == 0) {  // the moved points are b's own vertices: their true positions are known
    const Eigen::VectorXd err = (cmp.registration.moved - b.pose.inverse().apply(b.mesh.V)).rowwise().norm();
    state.counters["rms_true_mm"] = std::sqrt(err.squaredNorm() / static_cast<double>(err.size()));
  }
  state.counters["iterations"] = cmp.registration.iterations;
  // Where the time goes, seconds per stage (both surfaces).
  state.counters["s_registration"] = cmp.seconds.registration;
  state.counters["s_refine"] = cmp.seconds.refine;
  state.counters["s_features"] = cmp.seconds.features;
  state.counters["s_indices"] = cmp.seconds.indices;
  state.counters["s_scores"] = cmp.seconds.scores;
  state.counters["s_other"] = cmp.seconds.decimation + cmp.seconds.differences;
}

void Compare80kDecimated10k(benchmark::State& state) {
  run_compare(state, 80000, 10000);
}
void Compare80kFullResolutionSameSampling(benchmark::State& state) {
  run_compare(state, 80000, 0);
}
void Compare80kFullResolutionAgainst88k(benchmark::State& state) {
  run_compare(state, 88000, 0);
}
// The scan is a generated head with a face of other proportions than the
// reference's, with noise; the truth is the inverse of the pose applied.
void AutoFrame12kFaceHeadTurned150(benchmark::State& state) {
  Similarity T;
  T.R = Eigen::AngleAxisd(150.0 * std::numbers::pi / 180.0, Eigen::Vector3d(1.0, -2.0, 0.5).normalized())
            .toRotationMatrix();
  T.t = Eigen::Vector3d(40.0, -70.0, 25.0);
  const Mesh scan = transformed(infant_head(test::face_head(3)).mesh, T);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Mesh> refs = default_frame_references(HeadOptions{}, FaceCutOptions{});
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<const Mesh*> ptrs;
  for (const Mesh& r : refs) ptrs.push_back(&r);
  FrameEstimate e;
  for (auto _ : state) e = estimate_head_frame(scan, ptrs);
  state.counters["vertices_scan"] = static_cast<double>(scan.V.rows());
  state.counters["s_references_built"] = build_s;
  state.counters["rot_err_deg"] = test::rotation_error_deg(e.to_lps.R, T.R.transpose());
  state.counters["high_confidence"] = e.confidence == "high" ? 1.0 : 0.0;
  state.counters["margin"] = e.margin;
  state.counters["starts"] = e.starts;
}

void CompareRealHeads100kProcess(benchmark::State& state) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "cranio_bench_compare_real";
  fs::create_directories(dir);
  write_mesh(bench::mri_skin(100000), dir / "a.ply");
  write_mesh(test::turned(bench::mri_skin(110000), 10.0, Eigen::Vector3d(0.2, 1.0, 0.3)), dir / "b.ply");
  const std::string cmd = std::string(CRANIO_BINARY) + " --json '" + (dir / "summary.json").string() + "' compare '" +
                          (dir / "a.ply").string() + "' '" + (dir / "b.ply").string() + "' --input-frame LPS -o '" +
                          (dir / "out").string() + "' --pdf > /dev/null";
  bench::ProcessTimes p;
  for (auto _ : state) {
    fs::remove_all(dir / "out");
    p = bench::process_times(cmd);
    if (!p.ok || !fs::exists(dir / "out" / "report.pdf")) {
      state.SkipWithError("cranio compare failed or wrote no report.pdf");
      return;
    }
    state.SetIterationTime(p.wall_s);
  }
  bench::report_process_times(state, p);
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const auto& [step, s] : j.at("seconds").items())
    if (s.is_number()) state.counters["s_" + step] = s.get<double>();
  state.counters["rotation_deg"] = j.at("registration").at("quality").at("rotation_deg").get<double>();
}

BENCHMARK(CompareRealHeads100kProcess)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(Compare80kDecimated10k)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(Compare80kFullResolutionSameSampling)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(Compare80kFullResolutionAgainst88k)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(AutoFrame12kFaceHeadTurned150)->Unit(benchmark::kSecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
