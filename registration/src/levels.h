// Private: coarse-to-fine CPD. Each level runs EM (em_driver.h) on nested
// seeded subsets of both sets, from the previous level's transform and
// sigma^2; the finest level is the whole of both sets in their own order.
// Normalised coordinates throughout.
#pragma once

#include <cranio/registration.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "em_driver.h"

namespace cranio::reg {

// Independent seeded sample streams of one registration (CpdOptions::seed).
enum class SampleStream : std::uint64_t { FixedLevels = 1, MovingLevels = 2, FixedPrealign = 3, MovingPrealign = 4 };
inline std::uint64_t stream_seed(int seed, SampleStream s) {
  return static_cast<std::uint64_t>(seed) * 2 + static_cast<std::uint64_t>(s);
}

// Prefix subsets of a fixed seeded permutation: each level contains the
// previous one, and the finest level is the whole set in original order.
std::vector<Eigen::Index> permutation(Eigen::Index n, std::uint64_t seed);
// The first n rows of P in the order `perm` (all of P when n covers it).
MatrixX3d rows(const MatrixX3d& P, const std::vector<Eigen::Index>& perm, Eigen::Index n);

// Point counts (fixed, moving) per level, coarse to fine: the full sets,
// then successive divisions by level_factor while at least coarse_points
// remain, then coarse_points itself when the smallest level is still large.
std::vector<std::pair<Eigen::Index, Eigen::Index>> level_sizes(Eigen::Index N, Eigen::Index M, const CpdOptions& o);

// CPD's initial sigma^2: the mean squared distance over all pairs / 3.
double initial_sigma2(const MatrixX3d& X, const MatrixX3d& TY);

// Mean distance from a point to its nearest neighbour (sampled at about
// kSpacingSamples points): the annealing floor's scale.
constexpr Eigen::Index kSpacingSamples = 512;
double mean_spacing(const MatrixX3d& P);

// Multiple starts at the coarsest level (rigid and affine): EM from the
// model's start and from it turned by +-start_angle_deg about the fixed
// frame's x, y and z axes in turn; the run with the lowest negative
// log-likelihood goes on to the finer levels. With 30 % of the synthetic
// head cropped, one pose in 40 otherwise ends in a wrong basin 75 degrees
// off; 7 starts recover all 40 (bench cpd_rigid_cropped_head_40_poses).
// `note` names the winning start. Iterations of all starts are counted.
template <class Model>
EmOutcome run_starts(const MatrixX3d& X, const MatrixX3d& Y, double tolerance, const AnnealFloor& floor,
                     const CpdOptions& o, Model& model, std::string& note) {
  const Model start = model;
  const char* axes[] = {"x", "y", "z"};
  EmOutcome best;
  best.nll = std::numeric_limits<double>::infinity();
  int iterations = 0;
  for (int c = 0; c < o.starts; ++c) {
    Model m = start;
    const double sign = c % 2 == 1 ? 1.0 : -1.0;
    const int axis = (c - 1) / 2;
    if (c > 0)
      m.turn(Eigen::AngleAxisd(sign * o.start_angle_deg * std::numbers::pi / 180.0, Eigen::Vector3d::Unit(axis))
                 .toRotationMatrix());
    const EmOutcome r = run_em(X, Y, initial_sigma2(X, m.apply(Y)), tolerance, floor, o, m);
    iterations += r.iterations;
    if (r.nll < best.nll) {
      best = r;
      model = m;
      note = c == 0 ? "; start 1 of " + std::to_string(o.starts) + " (as given)"
                    : "; start " + std::to_string(c + 1) + " of " + std::to_string(o.starts) + " (" +
                          (sign > 0 ? "+" : "-") + std::to_string(static_cast<int>(std::lround(o.start_angle_deg))) +
                          " deg about " + axes[axis] + ")";
    }
  }
  best.iterations = iterations;
  return best;
}

// Runs `model` through the resolution levels; returns the last level's outcome
// with iterations summed.
template <class Model, class PrepareLevel>
EmOutcome run_levels(const MatrixX3d& X, const MatrixX3d& Y, double sigma2, const CpdOptions& o, Model& model,
                     PrepareLevel&& prepare, const std::string& stage, double sigma2_unit,
                     std::vector<CpdLevel>& report) {
  const auto levels = level_sizes(X.rows(), Y.rows(), o);
  const auto px = permutation(X.rows(), stream_seed(o.seed, SampleStream::FixedLevels));
  const auto py = permutation(Y.rows(), stream_seed(o.seed, SampleStream::MovingLevels));
  EmOutcome total;
  bool have_sigma = sigma2 > 0;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const auto t_level = std::chrono::steady_clock::now();
    const MatrixX3d Xl = rows(X, px, levels[l].first);
    const MatrixX3d Yl = rows(Y, py, levels[l].second);
    prepare(model, Yl);
    if (!have_sigma) {
      sigma2 = initial_sigma2(Xl, model.apply(Yl));
      have_sigma = true;
    }
    const bool finest = l + 1 == levels.size();
    const double h = o.anneal.enabled ? mean_spacing(Xl) : 0.0;
    // Stepwise release in the rigid and affine stages only: the nonrigid
    // stage starts from their pose, and its sigma^2 ends above the floor
    // when the fit is good; lowering it there only added iterations
    // (80k: 34 -> 50).
    const AnnealFloor floor{h * h, finest && !Model::kDeformable ? o.anneal.steps : 0, finest,
                            finest && !Model::kDeformable && o.anneal.keep};
    const double tol = finest ? o.tolerance : o.acceleration.coarse_tolerance;
    EmOutcome r;
    std::string start_note;
    if constexpr (!Model::kDeformable) {
      if (l == 0 && o.starts > 1) r = run_starts(Xl, Yl, tol, floor, o, model, start_note);
    }
    if (start_note.empty()) r = run_em(Xl, Yl, sigma2, tol, floor, o, model);
    report.push_back({stage, Xl.rows(), Yl.rows(), r.iterations, r.sigma2 * sigma2_unit,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_level).count(),
                      r.reason + start_note});
    total.iterations += r.iterations;
    total.converged = r.converged;
    total.reason = r.reason;
    sigma2 = r.sigma2;
  }
  total.sigma2 = sigma2;
  return total;
}

}  // namespace cranio::reg
