// Private: the one EM driver of CPD at one resolution level, with its step
// policies (adaptive over-relaxation, SQUAREM) and the annealing floor.
// All quantities in normalised coordinates (the fixed set's mean removed,
// divided by its RMS radius).
#pragma once

#include <cranio/core/kd_tree.h>
#include <cranio/registration.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "estep.h"

namespace cranio::reg {

// sigma^2 at or below this (normalised units) is an exact fit.
constexpr double kSigma2Floor = 1e-12;

// The E-step for the current sigma^2: exact and dense without acceleration
// or when the Gaussian reaches a large share of the points anyway, else
// truncated (KD-tree or grid radius search; estep.h).
EStep estep(const MatrixX3d& X, const KdTree* tree, const MatrixX3d& TY, double sigma2, const CpdOptions& o);

struct EmOutcome {
  int iterations = 0;
  bool converged = false;
  std::string reason = "max_iterations reached";
  double sigma2 = 0.0;
  double nll = 0.0;  // final negative log-likelihood (with the model's penalty)
};

// Annealing floor on sigma^2: while sigma^2 would fall below `value`, it is
// held there. Below the data's own point spacing the mixture stops being a
// smooth density and EM locks each point onto whichever neighbour is
// closest, freezing a wrong pose (observed: 5.9 degrees on a clean
// ellipsoid copy rotated 30 degrees, 1.7 degrees on the infant template).
// At the finest level (release) the floor is halved `steps` times, EM
// converging at each, and then released, and EM finishes freely. Released
// at once, the floor let the cropped synthetic head lock 3.7 degrees off,
// one step of its near-regular vertex lattice (docs/registration.md).
// Coarse levels keep their floor: they hand sigma at their own spacing to
// the next level, which anneals from there.
struct AnnealFloor {
  double value = 0.0;  // normalised units; 0 = none
  int steps = 0;
  bool release = false;
  bool keep_last = false;  // CpdOptions::anneal_keep: end at the last halved floor instead of none
  [[nodiscard]] bool active() const { return value > 0; }
  // The floored phase only has to find the basin: the coarse tolerance
  // suffices there; the full tolerance applies once sigma is free.
  [[nodiscard]] double tolerance(double tol, const CpdOptions& o) const {
    return active() ? std::max(tol, o.acceleration.coarse_tolerance) : tol;
  }
  // EM has converged with the floor in place: halve it while it still
  // binds (sigma^2 within this factor of it) and steps remain, else drop it.
  static constexpr double kBinding = 1.5;
  // `copy`: the moved points sit on fixed points (on_fixed_points), so a
  // free sigma can only sharpen the fit: the floor is released even when
  // keep_last asks to keep it.
  void lower(double sigma2, bool copy) {
    if (steps > 0 && sigma2 < kBinding * value) {
      value *= 0.5;
      --steps;
    } else if (keep_last && !copy) {
      release = false;  // EM has converged at the last floor: done
    } else {
      value = 0.0;
    }
  }
};

// Whether the moved points sit on fixed points, as a copy does and a
// different sampling does not: their median nearest-fixed distance is below
// a tenth of the floor's sigma (a resampling's is about the spacing).
bool on_fixed_points(const MatrixX3d& X, const KdTree* tree, const MatrixX3d& TY, double floor2);

// What one policy step reports to the driver. The step has already updated
// the model and the E-step `e` to the new parameters.
struct StepResult {
  bool exact = false;   // sigma^2 reached kSigma2Floor: stop
  double sigma2 = 0.0;  // the new sigma^2
  double nll = 0.0;     // negative log-likelihood (with penalty) at the new parameters
  int em_steps = 1;     // EM maps in this step: the likelihood test scales with it
};

// The data of one EM run, shared by the driver and its policy.
struct EmProblem {
  const MatrixX3d& X;
  const KdTree* tree;
  const MatrixX3d& Y;
  const CpdOptions& o;
  const AnnealFloor& floor;
  int& iterations;  // EM maps so far (M-steps), all policies
  // One M-step from `e` and the floor clamp: the new sigma^2.
  template <class Model>
  double mstep(Model& model, const EStep& e, double sigma2) const {
    const double s2 = model.mstep(e, X, Y, sigma2);
    ++iterations;
    return floor.active() ? std::max(s2, floor.value) : s2;
  }
};

// Adaptive over-relaxed EM (Salakhutdinov & Roweis, ICML 2003): each EM
// step is stretched by eta > 1 along its own direction; eta grows while the
// likelihood keeps improving and falls back to a plain EM step when it does
// not, so the likelihood never gets worse. EM alone crawls along the nearly
// flat directions of smooth head shapes. overrelax_max = 1 is plain EM.
class OverRelaxedStep {
 public:
  template <class Model>
  StepResult operator()(const EmProblem& pb, Model& model, EStep& e, double sigma2, double nll) {
    const CpdOptions& o = pb.o;
    const Eigen::VectorXd theta0 = model.params();
    StepResult r;
    r.sigma2 = pb.mstep(model, e, sigma2);
    if (!(r.sigma2 > kSigma2Floor)) {
      r.exact = true;
      return r;
    }
    const Eigen::VectorXd theta_em = model.params();
    if (eta_ > 1.0) {
      if constexpr (requires { model.extrapolate(theta0, eta_); })
        model.extrapolate(theta0, eta_);
      else
        model.set_params(theta0 + eta_ * (theta_em - theta0));
      EStep et = estep(pb.X, pb.tree, model.apply(pb.Y), r.sigma2, o);
      r.nll = et.nll + model.penalty(r.sigma2);
      if (r.nll < nll) {
        e = std::move(et);
        eta_ = std::min(eta_ * o.extrapolation.overrelax_growth, o.extrapolation.overrelax_max);
        failures_ = 0;
        return r;
      }
      model.set_params(theta_em);
      eta_ = 1.0;
      // Each failed stretch costs an E-step. Near convergence they all fail;
      // after repeated failures wait 1, 2, 4, ... plain steps before the next.
      if (++failures_ >= 2) wait_ = std::min(1 << std::min(failures_ - 2, 30), o.extrapolation.overrelax_max_wait);
    }
    e = estep(pb.X, pb.tree, model.apply(pb.Y), r.sigma2, o);
    r.nll = e.nll + model.penalty(r.sigma2);
    if (wait_ > 0)
      --wait_;
    else if (o.extrapolation.overrelax_max > 1.0)
      eta_ = o.extrapolation.overrelax_growth;
    return r;
  }
  void restart() {
    eta_ = 1.0;
    failures_ = wait_ = 0;
  }

 private:
  double eta_ = 1.0;
  int failures_ = 0;  // stretches failed in a row
  int wait_ = 0;      // plain steps left before the next stretch
};

// SQUAREM (Varadhan & Roland, Scand. J. Stat. 2008, scheme S3) for the
// rigid and affine stages: from two EM steps r = F(t0) - t0 and
// v = F(F(t0)) - 2 F(t0) + t0, jump to t0 - 2 a r + a^2 v with
// a = -|r| / |v| (at most -1, which is plain EM's second step), over the
// transform and sigma^2 together. On a deformed pair sigma^2 settles within
// a few steps and EM then crawls along the pose's flat directions: 73
// iterations at 8k, where each cycle of three E-steps covers many. A jump
// that does not lower the negative log-likelihood below the second EM
// step's falls back to that step, so the likelihood never gets worse.
class SquaremStep {
 public:
  template <class Model>
  StepResult operator()(const EmProblem& pb, Model& model, EStep& e, double sigma2, double) {
    auto pack = [&](double s2) {
      const Eigen::VectorXd theta = model.params();
      Eigen::VectorXd p(theta.size() + 1);
      p << theta, s2;
      return p;
    };
    // One EM map: M-step from `e`, then the E-step at the new parameters.
    StepResult r;
    r.em_steps = 2;
    auto em = [&](double& s2) {
      s2 = pb.mstep(model, e, s2);
      if (!(s2 > kSigma2Floor)) return false;
      e = estep(pb.X, pb.tree, model.apply(pb.Y), s2, pb.o);
      return true;
    };
    const Eigen::VectorXd t0 = pack(sigma2);
    double s2 = sigma2;
    r.exact = !em(s2);
    const Eigen::VectorXd t1 = pack(s2);
    if (!r.exact && pb.iterations < pb.o.max_iterations) r.exact = !em(s2);
    if (r.exact) return r;
    const Eigen::VectorXd t2 = pack(s2);
    const Eigen::VectorXd dr = t1 - t0, dv = t2 - t1 - dr;
    r.sigma2 = s2;
    r.nll = e.nll + model.penalty(s2);
    if (dv.norm() > 0) {
      const double a = std::min(-1.0, -dr.norm() / dv.norm());
      const Eigen::VectorXd tj = t0 - 2.0 * a * dr + a * a * dv;
      // sigma^2 held at the floor stays there (the jump lands on it exactly).
      const double sj = pb.floor.active() ? std::max(tj(tj.size() - 1), pb.floor.value) : tj(tj.size() - 1);
      if (a < -1.0 && sj > kSigma2Floor) {
        model.set_params(tj.head(tj.size() - 1));
        EStep ej = estep(pb.X, pb.tree, model.apply(pb.Y), sj, pb.o);
        if (ej.nll < e.nll) {
          e = std::move(ej);
          r.sigma2 = sj;
          r.nll = e.nll + model.penalty(sj);
        } else {
          model.set_params(t2.head(t2.size() - 1));
        }
      }
    }
    return r;
  }
  void restart() {}
};

// One EM run at one resolution: the policy proposes steps; the driver owns
// the stopping rules (likelihood and transform change, the nonrigid
// settling test), the annealing floor and the outcome.
template <class Model, class Policy>
EmOutcome drive_em(const MatrixX3d& X, const KdTree* tree, const MatrixX3d& Y, double sigma2, double tolerance,
                   AnnealFloor floor, const CpdOptions& o, Model& model, Policy& policy) {
  EmOutcome out;
  const EmProblem pb{X, tree, Y, o, floor, out.iterations};
  MatrixX3d TY = model.apply(Y);
  EStep e = estep(X, tree, TY, sigma2, o);
  double nll = e.nll + model.penalty(sigma2);
  while (out.iterations < o.max_iterations) {
    const StepResult s = policy(pb, model, e, sigma2, nll);
    if (s.exact) {
      sigma2 = kSigma2Floor;
      out.converged = true;
      out.reason = "exact fit (sigma^2 at its floor)";
      break;
    }
    MatrixX3d TYn = model.apply(Y);
    const double change = std::sqrt((TYn - TY).rowwise().squaredNorm().mean());
    const double sigma2_change = std::abs(s.sigma2 - sigma2) / sigma2;
    TY = std::move(TYn);
    sigma2 = s.sigma2;
    // Per EM map: a cycle of two maps may change the likelihood twice as much.
    const bool small_change = std::abs(s.nll - nll) <= s.em_steps * floor.tolerance(tolerance, o) * std::abs(s.nll);
    nll = s.nll;
    // Nonrigid stage (not its pre-alignment, whose pose the similarity-free
    // field keeps): points that move by a small fraction of sigma per
    // iteration, with sigma steady, only slide along the surface; the fit
    // is done. (sigma must be steady too: early on, a strongly regularised
    // step moves little while the fit is still improving.)
    const bool settled =
        Model::kDeformable && change < o.nonrigid.tolerance * std::sqrt(sigma2) && sigma2_change < o.nonrigid.tolerance;
    if (small_change || change < o.parameter_tolerance || settled) {
      if (floor.active() && floor.release) {
        // Converged on the smooth mixture: refine towards a free sigma.
        floor.lower(sigma2, floor.keep_last && floor.steps == 0 && on_fixed_points(X, tree, TY, floor.value));
        policy.restart();
        continue;
      }
      out.converged = true;
      out.reason = small_change ? "likelihood change below tolerance"
                   : settled    ? "moved points settled (nonrigid_tolerance)"
                                : "transform change below tolerance";
      break;
    }
  }
  out.sigma2 = sigma2;
  out.nll = nll;
  return out;
}

// EM at one level with the policy the options choose: SQUAREM for the
// rigid and affine stages when on, adaptive over-relaxation otherwise.
template <class Model>
EmOutcome run_em(const MatrixX3d& X, const MatrixX3d& Y, double sigma2, double tolerance, AnnealFloor floor,
                 const CpdOptions& o, Model& model) {
  std::unique_ptr<KdTree> tree;
  if (o.acceleration.enabled) tree = std::make_unique<KdTree>(X);
  if (!Model::kDeformable && o.extrapolation.squarem) {
    SquaremStep policy;
    return drive_em(X, tree.get(), Y, sigma2, tolerance, floor, o, model, policy);
  }
  OverRelaxedStep policy;
  return drive_em(X, tree.get(), Y, sigma2, tolerance, floor, o, model, policy);
}

}  // namespace cranio::reg
