// Coherent Point Drift: validation, normalisation, the rigid/affine stage
// and the nonrigid stage (each coarse to fine: levels.h, over the EM driver
// em_driver.h and the models models.h), and the correspondence map.
#include <cranio/core/assert.h>
#include <cranio/core/error.h>
#include <cranio/registration.h>

#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include <cranio/core/kd_tree.h>
#include "correspondence.h"
#include "estep.h"
#include "initial_alignment.h"
#include "levels.h"
#include "models.h"
#include "mstep.h"
#include "point_normals.h"

namespace cranio {
namespace {
using namespace cranio::reg;

// `role`: "moving" or "fixed", for the caller to name the file (ErrorContext::role).
void validate(const MatrixX3d& P, const char* role) {
  const ErrorContext ctx({}, {}, std::string(role) + " point set", role);
  if (P.rows() == 0) throw InputError("point set is empty", ctx, "give a mesh with vertices");
  if (P.rows() < 4)
    throw InputError("needs at least 4 points, got " + std::to_string(P.rows()), ctx,
                     "registration needs a surface, not a handful of points");
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    if (!P.row(i).allFinite())
      throw InputError("point " + std::to_string(i) + " has a NaN or infinite coordinate", ctx, "repair the mesh");
  const Eigen::RowVector3d mean = P.colwise().mean();
  const double spread = std::sqrt((P.rowwise() - mean).rowwise().squaredNorm().mean());
  if (!(spread > 1e-9 * (1.0 + mean.norm())))
    throw InputError("all points coincide (zero spread)", ctx, "give a real surface");
}

void validate(const CpdOptions& o) {
  // `sub`: the subsection holding `key`, empty for the node's own keys.
  auto bad = [](const std::string& sub, const std::string& key, const std::string& why) {
    throw InputError(why, {{}, {}, (sub.empty() ? "[registration] " : "[registration." + sub + "] ") + key});
  };
  if (!(o.outlier_weight >= 0 && o.outlier_weight < 1)) bad({}, "outlier_weight", "must be in [0, 1)");
  if (o.max_iterations < 1) bad({}, "max_iterations", "must be at least 1");
  if (!(o.tolerance > 0)) bad({}, "tolerance", "must be positive");
  if (!(o.parameter_tolerance >= 0)) bad({}, "parameter_tolerance", "must be non-negative");
  if (o.extrapolation.overrelax_max_wait < 0) bad("extrapolation", "overrelax_max_wait", "must be non-negative");
  if (!(o.nonrigid.beta > 0)) bad("nonrigid", "beta", "must be positive");
  if (!(o.nonrigid.lambda > 0)) bad("nonrigid", "lambda", "must be positive");
  if (o.nonrigid.control_points < 1) bad("nonrigid", "control_points", "must be at least 1");
  if (o.acceleration.coarse_points < 4) bad("acceleration", "coarse_points", "must be at least 4");
  if (!(o.acceleration.level_factor > 1)) bad("acceleration", "level_factor", "must be greater than 1");
  if (!(o.acceleration.truncation > 0 && o.acceleration.truncation < 1))
    bad("acceleration", "truncation", "must be in (0, 1)");
  if (!(o.acceleration.coarse_tolerance > 0)) bad("acceleration", "coarse_tolerance", "must be positive");
  if (!(o.nonrigid.tolerance >= 0)) bad("nonrigid", "tolerance", "must be non-negative");
  if (!(o.nonrigid.sliding_penalty >= 0)) bad("nonrigid", "sliding_penalty", "must be non-negative");
  if (o.nonrigid.prealign_points < 0) bad("nonrigid", "prealign_points", "must be non-negative");
  if (o.linear_points < 0) bad({}, "linear_points", "must be non-negative");
  if (o.anneal.steps < 0) bad("anneal", "steps", "must be non-negative");
  if (o.starts < 1 || o.starts > 7) bad({}, "starts", "must be 1 to 7 (the given start, then +- about x, y, z)");
  if (!(o.start_angle_deg > 0 && o.start_angle_deg <= 180)) bad({}, "start_angle_deg", "must be in (0, 180]");
}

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

// Stage 1, rigid or affine (also the nonrigid pre-alignment): the linear
// map moving -> fixed in original units; fills result's similarity and
// level report.
struct LinearStage {
  Eigen::Matrix4d linear = Eigen::Matrix4d::Identity();
  EmOutcome outcome;
};

LinearStage linear_stage(const MatrixX3d& moving, const MatrixX3d& X, const Normalisation& nx, const CpdOptions& o,
                         RegistrationResult& result) {
  const Normalisation ny = normalisation_of(moving);
  MatrixX3d Y = normalised(moving, ny);
  MatrixX3d Xr = X;  // the fixed set of this stage
  const int subset = o.mode == CpdMode::Nonrigid ? o.nonrigid.prealign_points : o.linear_points;
  if (subset > 0) {
    const Eigen::Index n = subset;
    if (Xr.rows() > n) Xr = rows(X, permutation(X.rows(), stream_seed(o.seed, SampleStream::FixedPrealign)), n);
    if (Y.rows() > n) Y = rows(Y, permutation(Y.rows(), stream_seed(o.seed, SampleStream::MovingPrealign)), n);
  }
  const RigidParams start = initial_alignment(Y, Xr, o.initial_alignment);
  const double unit = nx.scale * nx.scale;
  LinearStage out;
  Eigen::Matrix3d B;
  Eigen::Vector3d t;
  if (o.mode == CpdMode::Affine) {
    AffineModel m;
    m.p.B = start.R;
    out.outcome = run_levels(
        Xr, Y, 0.0, o, m, [](AffineModel&, const MatrixX3d&) {}, "affine", unit, result.levels);
    B = m.p.B;
    t = m.p.t;
  } else {
    RigidModel m;
    m.p = start;
    m.scale = o.estimate_scale;
    out.outcome = run_levels(
        Xr, Y, 0.0, o, m, [](RigidModel&, const MatrixX3d&) {}, "rigid", unit, result.levels);
    B = m.p.s * m.p.R;
    t = m.p.t;
    result.similarity.scale = m.p.s * nx.scale / ny.scale;
    result.similarity.R = m.p.R;
  }
  // x = nx.scale * (B (y - ny.mean) / ny.scale + t) + nx.mean
  const Eigen::Matrix3d L = B * (nx.scale / ny.scale);
  out.linear.topLeftCorner<3, 3>() = L;
  out.linear.topRightCorner<3, 1>() = nx.scale * t + nx.mean - L * ny.mean;
  result.similarity.t = out.linear.topRightCorner<3, 1>();
  return out;
}

// Stage 2, nonrigid, in fixed's normalisation: `moved` (original units) is
// deformed onto X; returns the outcome, `moved` holds the result.
EmOutcome nonrigid_stage(MatrixX3d& moved, const MatrixX3d& X, const Normalisation& nx, double sigma2,
                         const CpdOptions& o, RegistrationResult& result) {
  const MatrixX3d Y = normalised(moved, nx);
  NonrigidField field;
  field.lambda = o.nonrigid.lambda;
  const MatrixX3d ctrl = farthest_points(Y, o.nonrigid.control_points);
  field.C = Eigen::MatrixX3d::Zero(ctrl.rows(), 3);
  const Eigen::MatrixXd Gkk = gaussian_kernel(ctrl, ctrl, o.nonrigid.beta);
  // Held moments of the field: translation and rotation (6), and scale (7)
  // when the pre-alignment estimated it.
  const int held = o.nonrigid.rigid_prealign && o.nonrigid.similarity_free_deformation ? (o.estimate_scale ? 7 : 6) : 0;
  auto prepare = [&](NonrigidField& f, const MatrixX3d& Yl) {
    f.set_kernel(gaussian_kernel(Yl, ctrl, o.nonrigid.beta), Gkk);
    f.kernel.held_moments = held;
    if (held > 0) set_moments(f.kernel, Yl);
    f.kernel.sliding = o.nonrigid.sliding_penalty;
    if (o.nonrigid.sliding_penalty > 0) set_tangent(f.kernel, point_normals(Yl));
  };
  const EmOutcome outcome = run_levels(X, Y, sigma2, o, field, prepare, "nonrigid", nx.scale * nx.scale, result.levels);
  // The finest level is the whole of Y in its own order: its kernel is
  // still in place (rebuilding it would redo the tangent Gram matrix).
  CRANIO_ASSERT(field.kernel.G.rows() == Y.rows(), "nonrigid: the finest level must be the whole moving set");
  moved = field.apply(Y) * nx.scale;
  moved.rowwise() += nx.mean.transpose();
  return outcome;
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
  RegistrationResult result;
  result.mode = o.mode;
  const Normalisation nx = normalisation_of(fixed);
  const MatrixX3d X = normalised(fixed, nx);
  Eigen::Matrix4d linear = Eigen::Matrix4d::Identity();  // moving -> fixed, original units
  double sigma2 = 0.0;                                   // normalised by nx.scale^2
  EmOutcome outcome;
  if (o.mode != CpdMode::Nonrigid || o.nonrigid.rigid_prealign) {
    const LinearStage st = linear_stage(moving, X, nx, o, result);
    linear = st.linear;
    outcome = st.outcome;
    sigma2 = outcome.sigma2;
    result.iterations += outcome.iterations;
  }
  MatrixX3d moved =
      (moving * linear.topLeftCorner<3, 3>().transpose()).rowwise() + linear.topRightCorner<3, 1>().transpose();
  if (o.mode == CpdMode::Nonrigid) {
    outcome = nonrigid_stage(moved, X, nx, sigma2, o, result);
    result.iterations += outcome.iterations;
    sigma2 = outcome.sigma2;
  }
  result.transform = linear;
  result.moved = std::move(moved);
  result.sigma2 = sigma2 * nx.scale * nx.scale;
  result.converged = outcome.converged;
  result.stop_reason = outcome.reason;
  correspondence(fixed, o, result);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace cranio
