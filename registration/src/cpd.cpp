// Coherent Point Drift driver: validation, normalisation, coarse-to-fine
// EM with an adaptive (dense, or truncated by KD-tree or grid radius search) E-step, and the
// correspondence map.
#include <cranio/core/assert.h>
#include <cranio/core/error.h>
#include <cranio/registration.h>
#include <omp.h>

#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include <cranio/core/kd_tree.h>
#include "estep.h"
#include "initial_alignment.h"
#include "mstep.h"
#include "point_normals.h"

namespace cranio {
namespace {
using namespace cranio::reg;

constexpr double kSigma2Floor = 1e-12;  // normalised units: an exact fit

void validate(const MatrixX3d& P, const char* which) {
  const std::string field = std::string(which) + " point set";
  if (P.rows() == 0) throw InputError("point set is empty", {{}, {}, field}, "give a mesh with vertices");
  if (P.rows() < 4)
    throw InputError("needs at least 4 points, got " + std::to_string(P.rows()), {{}, {}, field},
                     "registration needs a surface, not a handful of points");
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (!P.row(i).allFinite())
      throw InputError("point " + std::to_string(i) + " has a NaN or infinite coordinate", {{}, {}, field},
                       "repair the mesh");
  const Eigen::RowVector3d mean = P.colwise().mean();
  const double spread = std::sqrt((P.rowwise() - mean).rowwise().squaredNorm().mean());
  if (!(spread > 1e-9 * (1.0 + mean.norm())))
    throw InputError("all points coincide (zero spread)", {{}, {}, field}, "give a real surface");
}

void validate(const CpdOptions& o) {
  auto bad = [](const std::string& key, const std::string& why) {
    throw InputError(why, {{}, {}, "[registration] " + key});
  };
  if (!(o.outlier_weight >= 0 && o.outlier_weight < 1)) bad("outlier_weight", "must be in [0, 1)");
  if (o.max_iterations < 1) bad("max_iterations", "must be at least 1");
  if (!(o.tolerance > 0)) bad("tolerance", "must be positive");
  if (!(o.parameter_tolerance >= 0)) bad("parameter_tolerance", "must be non-negative");
  if (!(o.beta > 0)) bad("beta", "must be positive");
  if (!(o.lambda > 0)) bad("lambda", "must be positive");
  if (o.control_points < 1) bad("control_points", "must be at least 1");
  if (o.coarse_points < 4) bad("coarse_points", "must be at least 4");
  if (!(o.level_factor > 1)) bad("level_factor", "must be greater than 1");
  if (!(o.truncation > 0 && o.truncation < 1)) bad("truncation", "must be in (0, 1)");
  if (!(o.coarse_tolerance > 0)) bad("coarse_tolerance", "must be positive");
  if (!(o.nonrigid_tolerance >= 0)) bad("nonrigid_tolerance", "must be non-negative");
  if (!(o.sliding_penalty >= 0)) bad("sliding_penalty", "must be non-negative");
  if (o.prealign_points < 0) bad("prealign_points", "must be non-negative");
  if (o.anneal_steps < 0) bad("anneal_steps", "must be non-negative");
  if (o.starts < 1 || o.starts > 7) bad("starts", "must be 1 to 7 (the given start, then +- about x, y, z)");
  if (!(o.start_angle_deg > 0 && o.start_angle_deg <= 180)) bad("start_angle_deg", "must be in (0, 180]");
}

// Scoped OpenMP thread count (restored on exit).
class ThreadScope {
 public:
  explicit ThreadScope(int threads) : previous_(omp_get_max_threads()) {
    if (threads > 0) omp_set_num_threads(threads);
  }
  ~ThreadScope() { omp_set_num_threads(previous_); }
  ThreadScope(const ThreadScope&) = delete;
  ThreadScope& operator=(const ThreadScope&) = delete;

 private:
  int previous_;
};

struct Normalisation {
  Eigen::Vector3d mean;
  double scale = 1.0;  // RMS distance to the mean
};

Normalisation normalisation_of(const MatrixX3d& P) {
  Normalisation n;
  n.mean = P.colwise().mean().transpose();
  n.scale = std::sqrt((P.rowwise() - n.mean.transpose()).rowwise().squaredNorm().mean());
  return n;
}

MatrixX3d normalised(const MatrixX3d& P, const Normalisation& n) {
  return (P.rowwise() - n.mean.transpose()) / n.scale;
}

// Prefix subsets of a fixed seeded permutation: each level contains the
// previous one, and the finest level is the whole set in original order.
std::vector<Eigen::Index> permutation(Eigen::Index n, std::uint64_t seed) {
  std::vector<Eigen::Index> p(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) p[static_cast<std::size_t>(i)] = i;
  std::mt19937_64 rng(seed);
  for (Eigen::Index i = n - 1; i > 0; --i)
    std::swap(p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(rng() % static_cast<std::uint64_t>(i + 1))]);
  return p;
}

MatrixX3d rows(const MatrixX3d& P, const std::vector<Eigen::Index>& perm, Eigen::Index n) {
  if (n >= P.rows()) return P;
  MatrixX3d out(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) out.row(i) = P.row(perm[static_cast<std::size_t>(i)]);
  return out;
}

// Point counts per level, coarse to fine: the full sets, then successive
// divisions by level_factor while at least coarse_points remain, then
// coarse_points itself when the smallest level is still large.
std::vector<std::pair<Eigen::Index, Eigen::Index>> level_sizes(Eigen::Index N, Eigen::Index M, const CpdOptions& o) {
  if (!o.accelerate) return {{N, M}};
  std::vector<double> n{static_cast<double>(std::max(N, M))};
  while (n.front() / o.level_factor >= o.coarse_points) n.insert(n.begin(), n.front() / o.level_factor);
  if (n.front() > 2.0 * o.coarse_points) n.insert(n.begin(), o.coarse_points);
  std::vector<std::pair<Eigen::Index, Eigen::Index>> levels;
  for (double k : n)
    levels.emplace_back(std::min<Eigen::Index>(N, static_cast<Eigen::Index>(k)),
                        std::min<Eigen::Index>(M, static_cast<Eigen::Index>(k)));
  levels.back() = {N, M};
  return levels;
}

double initial_sigma2(const MatrixX3d& X, const MatrixX3d& TY) {
  const double N = static_cast<double>(X.rows()), M = static_cast<double>(TY.rows());
  const double sx = X.rowwise().squaredNorm().sum(), sy = TY.rowwise().squaredNorm().sum();
  const Eigen::Vector3d mx = X.colwise().sum(), my = TY.colwise().sum();
  return (M * sx + N * sy - 2.0 * mx.dot(my)) / (3.0 * N * M);
}

// Neighbours per point above which the truncated E-step searches a uniform
// grid instead of the KD-tree (measured: the grid is faster from a few dozen).
constexpr double kGridNeighbours = 32.0;

// Dense when the Gaussian reaches a large share of the points anyway.
EStep estep(const MatrixX3d& X, const KdTree* tree, const MatrixX3d& TY, double sigma2, const CpdOptions& o) {
  if (!o.accelerate || !tree) return estep_dense(X, TY, sigma2, o.outlier_weight);
  const double r2 = 2.0 * sigma2 * std::log(1.0 / o.truncation);
  const Eigen::Index stride = std::max<Eigen::Index>(1, TY.rows() / 48);
  std::vector<std::pair<unsigned, double>> found;
  double count = 0, samples = 0;
  for (Eigen::Index m = 0; m < TY.rows(); m += stride, ++samples) {
    const double q[3] = {TY(m, 0), TY(m, 1), TY(m, 2)};
    tree->radius(q, r2, found);
    count += static_cast<double>(found.size());
  }
  if (count / samples > 0.2 * static_cast<double>(X.rows())) return estep_dense(X, TY, sigma2, o.outlier_weight);
  const double per_point = count / samples;
  return estep_truncated(X, *tree, TY, sigma2, o.outlier_weight, o.truncation,
                         per_point * static_cast<double>(TY.rows()), per_point > kGridNeighbours);
}

struct EmOutcome {
  int iterations = 0;
  bool converged = false;
  std::string reason = "max_iterations reached";
  double sigma2 = 0.0;
  double nll = 0.0;  // final negative log-likelihood (with the model's penalty)
};

// Annealing floor on sigma^2 (see run_em): held while active; at the finest
// level (release) it is halved `steps` times, EM converging at each, and
// then dropped. A floor that no longer binds is dropped at once.
struct AnnealFloor {
  double value = 0.0;  // normalised units; 0 = none
  int steps = 0;
  bool release = false;
  [[nodiscard]] bool active() const { return value > 0; }
  [[nodiscard]] double tolerance(double tol, const CpdOptions& o) const {
    // The floored phase only has to find the basin: the coarse tolerance
    // suffices there; the full tolerance applies once sigma is free.
    return active() ? std::max(tol, o.coarse_tolerance) : tol;
  }
  // EM has converged with the floor in place: lower it, or drop it.
  void lower(double sigma2) {
    if (steps > 0 && sigma2 < 1.5 * value) {
      value *= 0.5;
      --steps;
    } else {
      value = 0.0;
    }
  }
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
// The annealing floor, tolerances and outcome are as in run_em.
template <class Model>
EmOutcome run_squarem(const MatrixX3d& X, const KdTree* tree, const MatrixX3d& Y, double sigma2, double tolerance,
                      AnnealFloor floor, const CpdOptions& o, Model& model) {
  EmOutcome out;
  MatrixX3d TY = model.apply(Y);
  EStep e = estep(X, tree, TY, sigma2, o);
  double nll = e.nll;
  auto pack = [&](double s2) {
    const Eigen::VectorXd theta = model.params();
    Eigen::VectorXd p(theta.size() + 1);
    p << theta, s2;
    return p;
  };
  // One EM map: M-step from `e`, then the E-step at the new parameters.
  auto em = [&](EStep& ee, double& s2) {
    s2 = model.mstep(ee, X, Y, s2);
    ++out.iterations;
    if (floor.active()) s2 = std::max(s2, floor.value);
    if (!(s2 > kSigma2Floor)) return false;
    ee = estep(X, tree, model.apply(Y), s2, o);
    return true;
  };
  while (out.iterations < o.max_iterations) {
    const Eigen::VectorXd t0 = pack(sigma2);
    double s2 = sigma2;
    EStep e2 = e;
    bool exact = !em(e2, s2);
    const Eigen::VectorXd t1 = pack(s2);
    if (!exact && out.iterations < o.max_iterations) exact = !em(e2, s2);
    if (exact) {
      sigma2 = kSigma2Floor;
      out.converged = true;
      out.reason = "exact fit (sigma^2 at its floor)";
      break;
    }
    const Eigen::VectorXd t2 = pack(s2);
    const Eigen::VectorXd r = t1 - t0, v = t2 - t1 - r;
    double nll_new = e2.nll;
    if (v.norm() > 0) {
      const double a = std::min(-1.0, -r.norm() / v.norm());
      const Eigen::VectorXd tj = t0 - 2.0 * a * r + a * a * v;
      // sigma^2 held at the floor stays there (the jump lands on it exactly).
      const double sj = floor.active() ? std::max(tj(tj.size() - 1), floor.value) : tj(tj.size() - 1);
      if (a < -1.0 && sj > kSigma2Floor) {
        model.set_params(tj.head(tj.size() - 1));
        EStep ej = estep(X, tree, model.apply(Y), sj, o);
        if (ej.nll < e2.nll) {
          e2 = std::move(ej);
          s2 = sj;
          nll_new = e2.nll;
        } else {
          model.set_params(t2.head(t2.size() - 1));
        }
      }
    }
    const MatrixX3d TYn = model.apply(Y);
    const double change = std::sqrt((TYn - TY).rowwise().squaredNorm().mean());
    TY = TYn;
    e = std::move(e2);
    sigma2 = s2;
    // Over a cycle of at least two EM steps: the same per-step test as run_em.
    const bool small_change = std::abs(nll_new - nll) <= 2.0 * floor.tolerance(tolerance, o) * std::abs(nll_new);
    nll = nll_new;
    if (small_change || change < o.parameter_tolerance) {
      if (floor.active() && floor.release) {
        floor.lower(sigma2);
        continue;
      }
      out.converged = true;
      out.reason = small_change ? "likelihood change below tolerance" : "transform change below tolerance";
      break;
    }
  }
  out.sigma2 = sigma2;
  out.nll = nll;
  return out;
}

// One EM run at one resolution. `Model` provides apply(Y), mstep(e, X, Y, s2),
// penalty(sigma2) (regulariser added to the negative log-likelihood), and its
// parameters as a vector (params / set_params, which projects back onto
// the model's family).
//
// Annealing floor: while sigma^2 would fall below `floor.value`, it is held
// there. Below the data's own point spacing the mixture stops being a smooth
// density and EM locks each point onto whichever neighbour is closest,
// freezing a wrong pose (observed: 5.9 degrees on a clean ellipsoid copy
// rotated 30 degrees, 1.7 degrees on the infant template). Once EM has
// converged above it, the floor is halved `anneal_steps` times and then
// released, and EM finishes freely. Released at once, the floor let the
// cropped synthetic head lock 3.7 degrees off, one step of its near-regular
// vertex lattice (docs/registration.md).
//
// Adaptive over-relaxation (Salakhutdinov & Roweis, ICML 2003): each EM step
// is stretched by eta > 1 along its own direction; eta grows while the
// likelihood keeps improving and falls back to a plain EM step when it does
// not, so the likelihood never gets worse. EM alone crawls along the nearly
// flat directions of smooth head shapes.
//
// Coarse levels keep their floor (floor.release = false): they hand sigma at
// their own spacing to the next level, which anneals from there.
template <class Model>
EmOutcome run_em(const MatrixX3d& X, const MatrixX3d& Y, double sigma2, double tolerance, AnnealFloor floor,
                 const CpdOptions& o, Model& model) {
  std::unique_ptr<KdTree> tree;
  if (o.accelerate) tree = std::make_unique<KdTree>(X);
  if constexpr (!Model::kDeformable) {
    if (o.squarem) return run_squarem(X, tree.get(), Y, sigma2, tolerance, floor, o, model);
  }
  EmOutcome out;
  MatrixX3d TY = model.apply(Y);
  EStep e = estep(X, tree.get(), TY, sigma2, o);
  double nll = e.nll + model.penalty(sigma2);
  double eta = 1.0;
  for (int it = 0; it < o.max_iterations; ++it) {
    const Eigen::VectorXd theta0 = model.params();
    double s2 = model.mstep(e, X, Y, sigma2);
    ++out.iterations;
    if (floor.active()) s2 = std::max(s2, floor.value);
    if (!(s2 > kSigma2Floor)) {
      sigma2 = kSigma2Floor;
      out.converged = true;
      out.reason = "exact fit (sigma^2 at its floor)";
      break;
    }
    const Eigen::VectorXd theta_em = model.params();
    double nll_new = 0.0;
    MatrixX3d TYn;
    bool accepted = false;
    if (eta > 1.0) {
      model.set_params(theta0 + eta * (theta_em - theta0));
      TYn = model.apply(Y);
      EStep et = estep(X, tree.get(), TYn, s2, o);
      nll_new = et.nll + model.penalty(s2);
      if (nll_new < nll) {
        e = std::move(et);
        accepted = true;
        eta = std::min(eta * o.overrelax_growth, o.overrelax_max);
      } else {
        model.set_params(theta_em);
        eta = 1.0;
      }
    }
    if (!accepted) {
      TYn = model.apply(Y);
      e = estep(X, tree.get(), TYn, s2, o);
      nll_new = e.nll + model.penalty(s2);
      if (o.overrelax_max > 1.0) eta = o.overrelax_growth;
    }
    const double change = std::sqrt((TYn - TY).rowwise().squaredNorm().mean());
    const double sigma2_change = std::abs(s2 - sigma2) / sigma2;
    TY = std::move(TYn);
    sigma2 = s2;
    const bool small_change = std::abs(nll_new - nll) <= floor.tolerance(tolerance, o) * std::abs(nll_new);
    nll = nll_new;
    // Nonrigid stage (not its pre-alignment, whose pose the similarity-free
    // field keeps): points that move by a small fraction of sigma per
    // iteration, with sigma steady, only slide along the surface; the fit
    // is done. (sigma must be steady too: early on, a strongly regularised
    // step moves little while the fit is still improving.)
    const bool settled =
        Model::kDeformable && change < o.nonrigid_tolerance * std::sqrt(s2) && sigma2_change < o.nonrigid_tolerance;
    if (small_change || change < o.parameter_tolerance || settled) {
      if (floor.active() && floor.release) {
        floor.lower(sigma2);  // converged on the smooth mixture: refine towards a free sigma
        eta = 1.0;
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

struct RigidModel {
  static constexpr bool kDeformable = false;
  RigidParams p;
  bool scale = true;
  MatrixX3d apply(const MatrixX3d& Y) const { return p.apply(Y); }
  // (s R, t) as 12 numbers; set_params projects s R back onto a similarity
  // (polar decomposition: nearest rotation, mean singular value as scale).
  Eigen::VectorXd params() const {
    Eigen::VectorXd v(12);
    Eigen::Map<Eigen::Matrix3d>(v.data()) = p.s * p.R;
    v.tail<3>() = p.t;
    return v;
  }
  void set_params(const Eigen::VectorXd& v) {
    const Eigen::Matrix3d A = Eigen::Map<const Eigen::Matrix3d>(v.data());
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    p.R = svd.matrixU() * D * svd.matrixV().transpose();
    p.s = scale ? (svd.singularValues().array() * D.diagonal().array()).sum() / 3.0 : 1.0;
    p.t = v.tail<3>();
  }
  double mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double) {
    return mstep_rigid(e, X, Y, scale, p);
  }
  // Turns the current transform by Rc about the fixed set's origin.
  void turn(const Eigen::Matrix3d& Rc) {
    p.R = Rc * p.R;
    p.t = Rc * p.t;
  }
  double penalty(double) const { return 0.0; }
};

struct AffineModel {
  static constexpr bool kDeformable = false;
  AffineParams p;
  MatrixX3d apply(const MatrixX3d& Y) const { return p.apply(Y); }
  Eigen::VectorXd params() const {
    Eigen::VectorXd v(12);
    Eigen::Map<Eigen::Matrix3d>(v.data()) = p.B;
    v.tail<3>() = p.t;
    return v;
  }
  void set_params(const Eigen::VectorXd& v) {
    p.B = Eigen::Map<const Eigen::Matrix3d>(v.data());
    p.t = v.tail<3>();
  }
  double mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double) { return mstep_affine(e, X, Y, p); }
  void turn(const Eigen::Matrix3d& Rc) {
    p.B = Rc * p.B;
    p.t = Rc * p.t;
  }
  double penalty(double) const { return 0.0; }
};

struct NonrigidStep {
  static constexpr bool kDeformable = true;
  NonrigidModel kernel;  // for the current level's Y
  Eigen::MatrixX3d C;    // K x 3 coefficients, shared by all levels
  double lambda = 3.0;
  // The last T(Y): G C is an M x K product, and EM asks for the same one
  // again right after the M-step.
  mutable Eigen::MatrixX3d cached_C;
  mutable MatrixX3d cached_TY;
  void set_kernel(Eigen::MatrixXd G, const Eigen::MatrixXd& Gkk) {
    kernel.G = std::move(G);
    kernel.Gkk = Gkk;
    cached_C.resize(0, 3);
  }
  MatrixX3d apply(const MatrixX3d& Y) const {
    if (cached_C.rows() != C.rows() || cached_C != C || cached_TY.rows() != Y.rows()) {
      cached_TY = deformed(kernel, Y, C);
      cached_C = C;
    }
    return cached_TY;
  }
  Eigen::VectorXd params() const { return Eigen::Map<const Eigen::VectorXd>(C.data(), C.size()); }
  void set_params(const Eigen::VectorXd& v) { C = Eigen::Map<const Eigen::MatrixX3d>(v.data(), C.rows(), 3); }
  double mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double sigma2) {
    const double s2 = mstep_nonrigid(e, X, Y, kernel, lambda, sigma2, C, &cached_TY);
    cached_C = C;
    return s2;
  }
  // lambda/2 |v|^2_RKHS + mu/(2 sigma^2) sum |tangential v|^2 at the E-step's sigma^2.
  double penalty(double sigma2) const {
    double p = 0.5 * lambda * (C.transpose() * kernel.Gkk * C).trace();
    if (kernel.sliding > 0) p += 0.5 * kernel.sliding / sigma2 * tangential_energy(kernel, C);
    return p;
  }
};

// Mean distance from a point to its nearest neighbour (sampled).
double mean_spacing(const MatrixX3d& P) {
  const KdTree tree(P);
  const Eigen::Index stride = std::max<Eigen::Index>(1, P.rows() / 512);
  double sum = 0.0;
  int n = 0;
  for (Eigen::Index i = 0; i < P.rows(); i += stride, ++n) sum += std::sqrt(tree.nearest_other(P.row(i).data()));
  return sum / n;
}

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
  const auto px = permutation(X.rows(), static_cast<std::uint64_t>(o.seed) * 2 + 1);
  const auto py = permutation(Y.rows(), static_cast<std::uint64_t>(o.seed) * 2 + 2);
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
    const double h = o.anneal ? mean_spacing(Xl) : 0.0;
    // Stepwise release in the rigid and affine stages only: the nonrigid
    // stage starts from their pose, and its sigma^2 ends above the floor
    // when the fit is good; lowering it there only added iterations
    // (80k: 34 -> 50).
    const AnnealFloor floor{h * h, finest && !Model::kDeformable ? o.anneal_steps : 0, finest};
    const double tol = finest ? o.tolerance : o.coarse_tolerance;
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

// Farthest-point sample of K rows: even coverage for the control points.
MatrixX3d farthest_points(const MatrixX3d& P, int K) {
  const Eigen::Index n = std::min<Eigen::Index>(K, P.rows());
  MatrixX3d out(n, 3);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(P.rows(), std::numeric_limits<double>::infinity());
  Eigen::Index next = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    out.row(k) = P.row(next);
    d = d.cwiseMin((P.rowwise() - P.row(next)).rowwise().squaredNorm());
    d.maxCoeff(&next);
  }
  return out;
}

}  // namespace

std::string mode_name(CpdMode mode) {
  switch (mode) {
    case CpdMode::Affine:
      return "affine";
    case CpdMode::Nonrigid:
      return "nonrigid";
    case CpdMode::Rigid:
      break;
  }
  return "rigid";
}

RegistrationResult register_cpd(const MatrixX3d& moving, const MatrixX3d& fixed, const CpdOptions& o) {
  validate(moving, "moving");
  validate(fixed, "fixed");
  validate(o);
  const auto t0 = std::chrono::steady_clock::now();
  ThreadScope threads(o.threads);

  RegistrationResult result;
  result.mode = o.mode;
  const Normalisation nx = normalisation_of(fixed);
  const MatrixX3d X = normalised(fixed, nx);
  Eigen::Matrix4d linear = Eigen::Matrix4d::Identity();  // moving -> fixed, original units
  double sigma2 = 0.0;                                   // normalised by nx.scale^2
  EmOutcome outcome;

  // Stage 1: rigid or affine (also the nonrigid pre-alignment).
  if (o.mode != CpdMode::Nonrigid || o.rigid_prealign) {
    const Normalisation ny = normalisation_of(moving);
    MatrixX3d Y = normalised(moving, ny);
    MatrixX3d Xr = X;  // the fixed set of this stage
    if (o.mode == CpdMode::Nonrigid && o.prealign_points > 0) {
      const Eigen::Index n = o.prealign_points;
      if (Xr.rows() > n) Xr = rows(X, permutation(X.rows(), static_cast<std::uint64_t>(o.seed) * 2 + 3), n);
      if (Y.rows() > n) Y = rows(Y, permutation(Y.rows(), static_cast<std::uint64_t>(o.seed) * 2 + 4), n);
    }
    const RigidParams start = initial_alignment(Y, Xr, o.initial_alignment);
    Eigen::Matrix3d B;
    Eigen::Vector3d t;
    if (o.mode == CpdMode::Affine) {
      AffineModel m;
      m.p.B = start.R;
      outcome = run_levels(
          Xr, Y, 0.0, o, m, [](AffineModel&, const MatrixX3d&) {}, "affine", nx.scale * nx.scale, result.levels);
      B = m.p.B;
      t = m.p.t;
    } else {
      RigidModel m;
      m.p = start;
      m.scale = o.estimate_scale;
      outcome = run_levels(
          Xr, Y, 0.0, o, m, [](RigidModel&, const MatrixX3d&) {}, "rigid", nx.scale * nx.scale, result.levels);
      B = m.p.s * m.p.R;
      t = m.p.t;
      result.similarity.scale = m.p.s * nx.scale / ny.scale;
      result.similarity.R = m.p.R;
    }
    // x = nx.scale * (B (y - ny.mean) / ny.scale + t) + nx.mean
    const Eigen::Matrix3d L = B * (nx.scale / ny.scale);
    linear.topLeftCorner<3, 3>() = L;
    linear.topRightCorner<3, 1>() = nx.scale * t + nx.mean - L * ny.mean;
    result.similarity.t = linear.topRightCorner<3, 1>();
    sigma2 = outcome.sigma2;
    result.iterations += outcome.iterations;
  }
  MatrixX3d moved =
      (moving * linear.topLeftCorner<3, 3>().transpose()).rowwise() + linear.topRightCorner<3, 1>().transpose();

  // Stage 2: nonrigid, in fixed's normalisation.
  if (o.mode == CpdMode::Nonrigid) {
    const MatrixX3d Y = normalised(moved, nx);
    NonrigidStep step;
    step.lambda = o.lambda;
    const MatrixX3d ctrl = farthest_points(Y, o.control_points);
    step.C = Eigen::MatrixX3d::Zero(ctrl.rows(), 3);
    const Eigen::MatrixXd Gkk = gaussian_kernel(ctrl, ctrl, o.beta);
    const int held = o.rigid_prealign && o.similarity_free_deformation ? (o.estimate_scale ? 7 : 6) : 0;
    auto prepare = [&](NonrigidStep& s, const MatrixX3d& Yl) {
      s.set_kernel(gaussian_kernel(Yl, ctrl, o.beta), Gkk);
      s.kernel.held_moments = held;
      if (held > 0) set_moments(s.kernel, Yl);
      s.kernel.sliding = o.sliding_penalty;
      if (o.sliding_penalty > 0) set_tangent(s.kernel, point_normals(Yl));
    };
    outcome = run_levels(X, Y, sigma2, o, step, prepare, "nonrigid", nx.scale * nx.scale, result.levels);
    result.iterations += outcome.iterations;
    sigma2 = outcome.sigma2;
    // The finest level is the whole of Y in its own order: its kernel is
    // still in place (rebuilding it would redo the tangent Gram matrix).
    CRANIO_ASSERT(step.kernel.G.rows() == Y.rows(), "nonrigid: the finest level must be the whole moving set");
    moved = step.apply(Y) * nx.scale;
    moved.rowwise() += nx.mean.transpose();
  }

  result.transform = linear;
  result.moved = moved;
  result.sigma2 = sigma2 * nx.scale * nx.scale;
  result.converged = outcome.converged;
  result.stop_reason = outcome.reason;

  // Correspondence map (thesis 3.2): with equal isotropic Gaussians the
  // largest posterior for x_n belongs to the nearest moved centroid.
  const KdTree tree(result.moved);
  result.correspondence.resize(fixed.rows());
  result.match_distance.resize(fixed.rows());
#pragma omp parallel for schedule(static)
  for (Eigen::Index n = 0; n < fixed.rows(); ++n) {
    const double q[3] = {fixed(n, 0), fixed(n, 1), fixed(n, 2)};
    const auto [m, d2] = tree.nearest(q);
    result.correspondence(n) = static_cast<int>(m);
    result.match_distance(n) = std::sqrt(d2);
  }
  result.rms = std::sqrt(result.match_distance.squaredNorm() / static_cast<double>(fixed.rows()));
  if (o.posterior_points) {
    const KdTree tree_fixed(fixed);
    result.posterior_points = posterior_means(fixed, tree_fixed, result.moved, std::max(result.sigma2, 1e-12),
                                              o.outlier_weight, o.truncation);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace cranio
