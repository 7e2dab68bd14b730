// CPD registration benchmarks on synthetic heads with exact ground truth.
//   build/bench/bench_registration
// Cases (issue targets on the 2-core reference machine):
//   rigid 8k x 8k     to convergence, rotation error <= 0.05 deg, <= 0.5 s
//   rigid 80k x 88k   rotation error <= 0.1 deg, <= 10 s, peak RSS <= 1 GiB
//   nonrigid 8k x 8k  <= 1.5 s
//   nonrigid 80k x 80k full resolution <= 15 s
// Issue 20 (as processes: `cranio register` from the PLY files to the
// written one, timed from outside; moving and fixed sampled differently):
//   rigid 35k x 141k  <= 3 s, RMS to the true positions within 10 % of
//                     the figure before the speed work
//   rigid 8k x 8k     <= 0.3 s (8k x 9k here)
//   rigid 80k x 88k   for comparison with the in-process case
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cranio/core/kd_tree.h>
#include <cranio/registration.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include <cranio/io/mesh_io.h>
#include <cranio/synth.h>

#include "../tests/registration_cases.h"
#include "estep.h"
#include "process_seconds.h"
#include "real_cases.h"

namespace {
using namespace cranio;

struct Case {
  MatrixX3d moving, fixed;
  Similarity truth;
  MatrixX3d true_positions;  // where each moving point should land
};

// One head sampled twice (n_moving and n_fixed vertices, seed 11), the
// fixed sampling moved by a 40 deg / 30 mm / 0.85-1.2 similarity.
struct HeadPair {
  Mesh moving, fixed;
  Similarity truth;
};
HeadPair resampled_pair(int n_moving, int n_fixed) {
  HeadOptions o;
  o.seed = 11;
  o.vertices = n_moving;
  HeadPair p{infant_head(o).mesh, {}, random_similarity({40.0, 30.0, 0.85, 1.2}, 3)};
  o.vertices = n_fixed;
  p.fixed = infant_head(o).mesh;
  p.fixed.V = p.truth.apply(p.fixed.V);
  return p;
}

Case make_case(int n_moving, int n_fixed, bool deform) {
  if (deform) {
    // Same sampling on both sides so that every point has a true target;
    // similarity-free bumps of up to 8 mm along the normals.
    HeadOptions o;
    o.vertices = n_moving;
    o.seed = 11;
    const test::DeformedCase d = test::deformed_case(infant_head(o).mesh, 8.0, 5);
    return {d.moving, d.fixed, d.pose, d.fixed};
  }
  const HeadPair p = resampled_pair(n_moving, n_fixed);
  return {p.moving.V, p.fixed.V, p.truth, p.truth.apply(p.moving.V)};
}

long peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;
}

void run(benchmark::State& state, const Case& c, CpdOptions o) {
  RegistrationResult r;
  for (auto _ : state) r = register_cpd(c.moving, c.fixed, o);
  state.counters["rot_err_deg"] = test::rotation_error_deg(r.similarity.R, c.truth.R);
  state.counters["iterations"] = r.iterations;
  state.counters["converged"] = r.converged;
  const Eigen::VectorXd err = (r.moved - c.true_positions).rowwise().norm();
  state.counters["mean_err_mm"] = err.mean();
  state.counters["rms_true_mm"] = std::sqrt(err.squaredNorm() / static_cast<double>(err.size()));
  state.counters["surface_rms_mm"] = r.rms;
  state.counters["peak_rss_MB"] = static_cast<double>(peak_rss_mb());
  state.counters["N"] = static_cast<double>(c.fixed.rows());
  state.counters["M"] = static_cast<double>(c.moving.rows());
  std::string levels;
  for (const auto& l : r.levels)
    levels += l.stage + " " + std::to_string(l.fixed_points) + ":" + std::to_string(l.iterations) + "it/" +
              std::to_string(l.seconds).substr(0, 5) + "s ";
  state.SetLabel(levels);
}

// `cranio register --mode rigid` as a process from the meshes' PLY files in
// `name` (a temporary folder) to the written one; the moved vertices against
// their true positions.
void time_register_process(benchmark::State& state, const Mesh& moving, const Mesh& fixed,
                           const MatrixX3d& true_positions, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / name;
  fs::create_directories(dir);
  write_mesh(moving, dir / "moving.ply");
  write_mesh(fixed, dir / "fixed.ply");
  const std::string cmd = std::string(CRANIO_BINARY) + " register '" + (dir / "moving.ply").string() + "' '" +
                          (dir / "fixed.ply").string() + "' -o '" + (dir / "moved.ply").string() +
                          "' --mode rigid > /dev/null";
  bench::ProcessTimes t;
  for (auto _ : state) {
    fs::remove(dir / "moved.ply");
    t = bench::process_times(cmd);
    if (!t.ok) {
      state.SkipWithError("cranio register failed");
      return;
    }
    state.SetIterationTime(t.wall_s);
  }
  bench::report_process_times(state, t);
  const Mesh moved = read_mesh(dir / "moved.ply");
  const Eigen::VectorXd err = (moved.V - true_positions).rowwise().norm();
  state.counters["rms_true_mm"] = std::sqrt(err.squaredNorm() / static_cast<double>(err.size()));
  state.counters["mean_err_mm"] = err.mean();
  state.counters["N"] = static_cast<double>(fixed.V.rows());
  state.counters["M"] = static_cast<double>(moving.V.rows());
}

// The generator's head sampled twice, as a process.
void run_process(benchmark::State& state, int n_moving, int n_fixed) {
  const HeadPair p = resampled_pair(n_moving, n_fixed);
  time_register_process(state, p.moving, p.fixed, p.truth.apply(p.moving.V),
                        "cranio_bench_register_" + std::to_string(n_moving));
}

// The held-out real cases: the real MRI skin decimated to 8.8k vertices,
// subdivided once (about 35k, moving) and twice (about 141k, fixed); the
// fixed copy posed by 40 degrees, scale 1.1, and 0.1 mm noise. The moving
// vertices are fixed vertices before the pose, so their true positions are
// the pose applied to them. `subdivisions` 0/0: the 8.8k scan onto itself.
struct RealPair {
  Mesh moving, fixed;
  MatrixX3d true_positions;
};
RealPair real_pair(int moving_subdivisions, int fixed_subdivisions) {
  const Mesh base = bench::mri_skin(8800);
  RealPair p{base, base, {}};
  for (int i = 0; i < moving_subdivisions; ++i) p.moving = test::subdivide_midpoint(p.moving);
  for (int i = 0; i < fixed_subdivisions; ++i) p.fixed = test::subdivide_midpoint(p.fixed);
  const Similarity pose = bench::held_out_pose(p.fixed.V);
  p.fixed.V = pose.apply(p.fixed.V);
  bench::add_noise(p.fixed.V, 0.1, 7);
  p.true_positions = pose.apply(p.moving.V);
  return p;
}
void run_real_process(benchmark::State& state, int moving_subdivisions, int fixed_subdivisions) {
  const RealPair p = real_pair(moving_subdivisions, fixed_subdivisions);
  time_register_process(
      state, p.moving, p.fixed, p.true_positions,
      "cranio_bench_real_register_" + std::to_string(moving_subdivisions) + std::to_string(fixed_subdivisions));
}
void BM_rigid_real_35k_141k_process(benchmark::State& s) {
  run_real_process(s, 1, 2);
}
void BM_rigid_real_8k_process(benchmark::State& s) {
  run_real_process(s, 0, 0);
}
// Page faults per EM iteration on the real 33k x 131k pair, in process: the
// minor faults of a second register_cpd (the first warms the allocator)
// over its iterations, against the pages of the iteration's large buffers
// (the moved points and the E-step's P1, Pt1, PX for both sets, in
// doubles). Under 1 % means no iteration maps its buffers anew.
void BM_rigid_real_faults_per_iteration(benchmark::State& state) {
  const RealPair p = real_pair(1, 2);
  const Mesh &moving = p.moving, &fixed = p.fixed;
  CpdOptions o;
  o.linear_points = 0;  // every point: the finest level's buffers at full size
  RegistrationResult r = register_cpd(moving.V, fixed.V, o);
  long faults = 0;
  for (auto _ : state) {
    rusage before{}, after{};
    getrusage(RUSAGE_SELF, &before);
    r = register_cpd(moving.V, fixed.V, o);
    getrusage(RUSAGE_SELF, &after);
    faults = after.ru_minflt - before.ru_minflt;
  }
  const double M = static_cast<double>(moving.V.rows()), N = static_cast<double>(fixed.V.rows());
  const double buffer_pages = 8.0 * (3.0 * M + 3.0 * N + M + N + 3.0 * M) / 4096.0;
  const double per_iteration = static_cast<double>(faults) / std::max(1, r.iterations);
  state.counters["iterations"] = r.iterations;
  state.counters["faults"] = static_cast<double>(faults);
  state.counters["faults_per_iteration"] = per_iteration;
  state.counters["buffer_pages"] = buffer_pages;
  state.counters["percent_of_buffer_pages"] = 100.0 * per_iteration / buffer_pages;
}
void BM_rigid_8k_process(benchmark::State& s) {
  run_process(s, 8000, 8800);
}
void BM_rigid_35k_141k_process(benchmark::State& s) {
  run_process(s, 35000, 141000);
}
void BM_rigid_80k_88k_process(benchmark::State& s) {
  run_process(s, 80000, 88000);
}
void BM_rigid_35k_141k(benchmark::State& s) {
  static const Case c = make_case(35000, 141000, false);
  run(s, c, {});
}

// Issue 20's floor: one pass over the points, a KD-tree over the fixed
// points plus one truncated E-step of the moved points at the final
// sigma^2; the rigid finest level's time per EM iteration is reported as a
// multiple of it (target <= 3).
void one_pass(benchmark::State& s, int n_moving, int n_fixed) {
  const Case c = make_case(n_moving, n_fixed, false);
  const CpdOptions o;
  const RegistrationResult r = register_cpd(c.moving, c.fixed, o);
  double pass = 0.0;
  for (auto _ : s) {
    const auto t0 = std::chrono::steady_clock::now();
    const KdTree tree(c.fixed);
    const reg::EStep e = reg::estep_truncated(c.fixed, tree, r.moved, r.sigma2, o.outlier_weight,
                                              o.acceleration.truncation, 64.0 * static_cast<double>(r.moved.rows()));
    benchmark::DoNotOptimize(e.Np);
    pass = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const CpdLevel& finest = r.levels.back();
  const double per_iteration = finest.seconds / std::max(1, finest.iterations);
  s.counters["pass_ms"] = 1e3 * pass;
  s.counters["finest_ms_per_iteration"] = 1e3 * per_iteration;
  s.counters["finest_iterations"] = finest.iterations;
  s.counters["multiple_of_pass"] = per_iteration / pass;
}
void BM_one_pass_80k(benchmark::State& s) {
  one_pass(s, 80000, 88000);
}
void BM_one_pass_35k_141k(benchmark::State& s) {
  one_pass(s, 35000, 141000);
}

void BM_rigid_8k(benchmark::State& s) {
  static const Case c = make_case(8000, 8000, false);
  run(s, c, {});
}
void BM_rigid_80k(benchmark::State& s) {
  static const Case c = make_case(80000, 88000, false);
  run(s, c, {});
}
// Nonrigid on the deformed head, default preset (nonrigid_tolerance 1e-2)
// and, for comparison, run to the likelihood tolerance (nonrigid_tolerance 0).
void nonrigid(benchmark::State& s, const Case& c, bool early_stop) {
  CpdOptions o;
  o.mode = CpdMode::Nonrigid;
  if (!early_stop) o.nonrigid.tolerance = 0.0;
  run(s, c, o);
}
const Case& deformed_8k() {
  static const Case c = make_case(8000, 8000, true);
  return c;
}
const Case& deformed_80k() {
  static const Case c = make_case(80000, 80000, true);
  return c;
}
void BM_nonrigid_8k(benchmark::State& s) {
  nonrigid(s, deformed_8k(), true);
}
void BM_nonrigid_80k(benchmark::State& s) {
  nonrigid(s, deformed_80k(), true);
}
void BM_nonrigid_8k_no_early_stop(benchmark::State& s) {
  nonrigid(s, deformed_8k(), false);
}
void BM_nonrigid_80k_no_early_stop(benchmark::State& s) {
  nonrigid(s, deformed_80k(), false);
}
// Why a deformation with a net rotation is not recoverable from the surface
// (docs/registration.md): rigid fits of the infant template with radial
// bumps (true rotation 0) for seeds 1-8. Reports the rotation range and for how many seeds the fitted
// pose has a lower surface RMS than the true pose.
void BM_bumped_template_rigid_bias(benchmark::State& s) {
  const std::filesystem::path file = CRANIO_SHARED_DATA "/infant-template/CutExternalHeadSurface.vtp";
  if (!std::filesystem::exists(file)) {
    s.SkipWithError("../shared/data is missing");
    return;
  }
  const MatrixX3d moving = read_mesh(file).V;
  const KdTree tree(moving);
  double lo = 1e9, hi = 0.0;
  int better_rotated = 0;
  for (auto _ : s)
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const MatrixX3d bumped = moving + test::smooth_displacement(moving, 8.0, seed);
      const RegistrationResult r = register_cpd(moving, bumped);
      const double deg = test::rotation_error_deg(r.similarity.R, Eigen::Matrix3d::Identity());
      lo = std::min(lo, deg);
      hi = std::max(hi, deg);
      double s2 = 0.0;
      for (Eigen::Index i = 0; i < bumped.rows(); ++i) s2 += tree.nearest(bumped.row(i).data()).second;
      better_rotated += r.rms < std::sqrt(s2 / static_cast<double>(bumped.rows())) ? 1 : 0;
    }
  s.counters["rot_min_deg"] = lo;
  s.counters["rot_max_deg"] = hi;
  s.counters["seeds_fitting_better_rotated"] = better_rotated;
}
// Issue 4, item 1d beyond the unit test's ten poses: the synthetic head
// (4000 vertices) with 30 % of the fixed surface cropped at the face, poses
// up to 45 degrees, 30 % translation and scale 0.8-1.25, seeds 1-40, with
// the default single start and with 7 coarse-level starts. Reports how many
// meet 0.5 degrees, 0.5 mm and 0.5 %, and the worst rotation error.
void BM_rigid_cropped_head_40_poses(benchmark::State& s) {
  HeadOptions o;
  o.vertices = 4000;
  o.open_base = true;
  const MatrixX3d moving = infant_head(o).mesh.V;
  const double size = (moving.colwise().maxCoeff() - moving.colwise().minCoeff()).norm();
  for (auto _ : s)
    for (int starts : {1, 7}) {
      CpdOptions c;
      c.starts = starts;
      int met = 0;
      double worst = 0.0, seconds = 0.0;
      for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        const Similarity T = random_similarity({45.0, 0.3 * size, 0.8, 1.25}, seed);
        const MatrixX3d fixed = test::crop_face(moving, T.apply(moving), 0.3);
        const RegistrationResult r = register_cpd(moving, fixed, c);
        const test::PoseError e = test::pose_error(r, T, moving);
        met += e.rotation_deg <= 0.5 && e.translation_mm <= 0.5 && e.scale_rel <= 0.005 ? 1 : 0;
        worst = std::max(worst, e.rotation_deg);
        seconds += r.seconds;
      }
      const std::string tag = "_" + std::to_string(starts) + "_start" + (starts > 1 ? "s" : "");
      s.counters["poses_met" + tag] = met;
      s.counters["worst_rot_deg" + tag] = worst;
      s.counters["mean_seconds" + tag] = seconds / 40.0;
    }
}
// Issue 4, item 3 on the infant template over seeds 1-6 (the unit test runs
// 1-3): mean distance to the true positions for default nonrigid and rigid,
// and for Myronenko's model (thesis preset values) on seed 1.
void BM_template_true_positions(benchmark::State& s) {
  const std::filesystem::path file = CRANIO_SHARED_DATA "/infant-template/CutExternalHeadSurface.vtp";
  if (!std::filesystem::exists(file)) {
    s.SkipWithError("../shared/data is missing");
    return;
  }
  const Mesh mesh = read_mesh(file);
  double lo = 1e9, hi = 0.0, rigid_lo = 1e9, myronenko = 0.0, seconds = 0.0;
  for (auto _ : s)
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const test::DeformedCase c = test::deformed_case(mesh, 8.0, seed);
      CpdOptions o;
      o.mode = CpdMode::Nonrigid;
      const RegistrationResult r = register_cpd(c.moving, c.fixed, o);
      const double e = test::true_position_error(r.moved, c);
      lo = std::min(lo, e);
      hi = std::max(hi, e);
      seconds = std::max(seconds, r.seconds);
      rigid_lo = std::min(rigid_lo, test::true_position_error(register_cpd(c.moving, c.fixed).moved, c));
      if (seed == 1) {
        o.nonrigid.beta = 2.0;
        o.nonrigid.lambda = 3.0;
        o.nonrigid.similarity_free_deformation = false;
        o.nonrigid.sliding_penalty = 0.0;
        myronenko = test::true_position_error(register_cpd(c.moving, c.fixed, o).moved, c);
      }
    }
  s.counters["nonrigid_err_min_mm"] = lo;
  s.counters["nonrigid_err_max_mm"] = hi;
  s.counters["nonrigid_max_seconds"] = seconds;
  s.counters["rigid_err_min_mm"] = rigid_lo;
  s.counters["myronenko_err_seed1_mm"] = myronenko;
}
void BM_rigid_8k_dense(benchmark::State& s) {
  static const Case c = make_case(8000, 8000, false);
  CpdOptions o;
  o.acceleration.enabled = false;
  o.extrapolation.squarem = false;  // one E-step per iteration
  o.max_iterations = 30;
  run(s, c, o);
}

}  // namespace

// One table instead of a BENCHMARK(...) chain per case.
int main(int argc, char** argv) {
  struct Entry {
    const char* name;
    void (*run)(benchmark::State&);
    int iterations;
  };
  const Entry cases[] = {
      {"cpd_rigid_8k", BM_rigid_8k, 3},
      {"cpd_rigid_80k_88k", BM_rigid_80k, 1},
      {"cpd_rigid_35k_141k", BM_rigid_35k_141k, 1},
      {"cpd_rigid_35k_141k_process", BM_rigid_35k_141k_process, 2},
      {"cpd_rigid_8k_process", BM_rigid_8k_process, 3},
      {"cpd_rigid_80k_88k_process", BM_rigid_80k_88k_process, 1},
      {"cpd_rigid_real_35k_141k_process", BM_rigid_real_35k_141k_process, 2},
      {"cpd_rigid_real_8k_process", BM_rigid_real_8k_process, 3},
      {"cpd_rigid_real_faults_per_iteration", BM_rigid_real_faults_per_iteration, 1},
      {"cpd_one_pass_80k", BM_one_pass_80k, 3},
      {"cpd_one_pass_35k_141k", BM_one_pass_35k_141k, 3},
      {"cpd_nonrigid_8k", BM_nonrigid_8k, 3},
      {"cpd_nonrigid_80k", BM_nonrigid_80k, 1},
      {"cpd_nonrigid_8k_no_early_stop", BM_nonrigid_8k_no_early_stop, 3},
      {"cpd_nonrigid_80k_no_early_stop", BM_nonrigid_80k_no_early_stop, 1},
      {"cpd_bumped_template_rigid_bias", BM_bumped_template_rigid_bias, 1},
      {"cpd_nonrigid_template_true_positions", BM_template_true_positions, 1},
      {"cpd_rigid_cropped_head_40_poses", BM_rigid_cropped_head_40_poses, 1},
      {"cpd_rigid_8k_dense_30_iterations", BM_rigid_8k_dense, 1},
  };
  for (const Entry& e : cases) {
    auto* b = benchmark::RegisterBenchmark(e.name, e.run)->Unit(benchmark::kMillisecond)->Iterations(e.iterations);
    if (std::string(e.name).ends_with("_process")) b->UseManualTime();  // the child's wall time
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
