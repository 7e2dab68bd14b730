// Robust point-to-plane refinement of a similarity (Chen & Medioni's
// point-to-plane ICP, linearised; Huber-weighted IRLS).
#include <cranio/core/closest_point.h>
#include <cranio/core/error.h>
#include <cranio/registration.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cranio {
namespace {

MatrixX3d face_normals(const Mesh& m) {
  MatrixX3d n(m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::RowVector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::RowVector3d x = (b - a).cross(c - a);
    const double len = x.norm();
    n.row(f) = len > 0 ? Eigen::RowVector3d(x / len) : Eigen::RowVector3d::Zero();
  }
  return n;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The small similarity (translation t, rotation w, log-scale s about c)
// as a finite one: x -> e^s R(w) (x - c) + c + t.
Similarity step_similarity(const Eigen::Matrix<double, 7, 1>& p, const Eigen::Vector3d& c) {
  Similarity s;
  const Eigen::Vector3d w = p.segment<3>(3);
  const double angle = w.norm();
  s.R = angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  s.scale = std::exp(p(6));
  s.t = c + p.head<3>() - s.scale * s.R * c;
  return s;
}

// IRLS weight of residual r (mm): Huber's (1 within the threshold, then
// threshold / |r|), or Tukey's biweight (1 - (r / c)^2)^2, 0 beyond c.
double weight(double r, double threshold, bool tukey) {
  const double a = std::abs(r);
  if (tukey) {
    if (a >= threshold) return 0.0;
    const double u = 1.0 - (r / threshold) * (r / threshold);
    return u * u;
  }
  return a <= threshold ? 1.0 : threshold / a;
}

// The stall rule (SurfaceRefineOptions::stall_iterations) within a phase.
struct Stall {
  double best = std::numeric_limits<double>::infinity();
  int since = 0;  // iterations since the RMS last fell below best - stall_mm
  bool stalls(double rms, const SurfaceRefineOptions& o) {
    if (rms < best - o.stall_mm) {
      best = rms;
      since = 0;
      return false;
    }
    best = std::min(best, rms);
    return o.stall_iterations > 0 && ++since >= o.stall_iterations;
  }
};

void check(const Mesh& target, const SurfaceRefineOptions& o) {
  if (target.F.rows() == 0) throw InputError("the surface to refine onto has no faces");
  if (o.max_iterations < 0 || !(o.tolerance_mm > 0) || !(o.huber_k > 0) || !(o.tukey_c >= 0) ||
      o.closest_point_candidates < 1 || o.stall_iterations < 0 || !(o.stall_mm >= 0))
    throw ConfigError(
        "[refine]: max_iterations >= 0, tolerance_mm > 0, huber_k > 0, tukey_c >= 0, closest_point_candidates >= 1, "
        "stall_iterations >= 0, stall_mm >= 0");
}

}  // namespace

SurfaceRefineResult refine_onto_surface(const MatrixX3d& moving, const Mesh& target, const SurfaceRefineOptions& o) {
  // (The overload below checks the target and the options.)
  const ClosestPoint closest(target, static_cast<std::size_t>(o.closest_point_candidates));
  return refine_onto_surface(moving, target, closest, o);
}

SurfaceRefineResult refine_onto_surface(const MatrixX3d& moving, const Mesh& target, const ClosestPoint& closest,
                                        const SurfaceRefineOptions& o) {
  check(target, o);
  const MatrixX3d normals = face_normals(target);
  SurfaceRefineResult out;
  out.moved = moving;
  const Eigen::Index n = moving.rows();
  std::vector<Eigen::Vector3d> q(static_cast<std::size_t>(n)), nq(static_cast<std::size_t>(n));
  std::vector<char> inside(static_cast<std::size_t>(n));
  bool tukey = false;  // the second, redescending phase
  Stall stall;
  for (int it = 0; it < o.max_iterations; ++it) {
#pragma omp parallel for schedule(static)
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const ClosestPoint::Hit h = closest.nearest(out.moved.row(j).transpose());
      inside[k] = !h.on_boundary && h.face >= 0;
      q[k] = h.point;
      nq[k] = h.face >= 0 ? Eigen::Vector3d(normals.row(h.face).transpose()) : Eigen::Vector3d::Zero();
    }
    std::vector<double> r, abs_r;
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(j);
      r.push_back(inside[k] ? (q[k] - out.moved.row(j).transpose()).dot(nq[k]) : 0.0);
      if (inside[k]) abs_r.push_back(std::abs(r.back()));
    }
    if (abs_r.size() < 7) break;
    // Robust sigma from the median absolute residual (1.4826: Gaussian).
    const double threshold = std::max(1e-9, (tukey ? o.tukey_c : o.huber_k) * 1.4826 * median(abs_r));
    const Eigen::Vector3d c = out.moved.colwise().mean().transpose();
    Eigen::Matrix<double, 7, 7> A = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> b = Eigen::Matrix<double, 7, 1>::Zero();
    double sum2 = 0.0;
    Eigen::Index weighted = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(j);
      if (!inside[k]) continue;
      const Eigen::Vector3d x = out.moved.row(j).transpose() - c;
      Eigen::Matrix<double, 7, 1> row;
      row << nq[k], x.cross(nq[k]), o.estimate_scale ? x.dot(nq[k]) : 0.0;
      sum2 += r[k] * r[k];  // rms_mm is over every point used, weighted or not
      const double w = weight(r[k], threshold, tukey);
      if (w == 0.0) continue;
      ++weighted;
      A += w * row * row.transpose();
      b += w * r[k] * row;
    }
    if (weighted < 7) break;
    if (!o.estimate_scale) A(6, 6) = 1.0;
    const Similarity step = step_similarity(A.ldlt().solve(b), c);
    const MatrixX3d next = step.apply(out.moved);
    // Convergence is judged along the normals: on a near-spherical head a
    // rotation about the centre slides the points along the surface at no
    // cost, and that creep changes no distance to it.
    double moved_by = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto k = static_cast<std::size_t>(j);
      if (inside[k]) moved_by = std::max(moved_by, std::abs((next.row(j) - out.moved.row(j)).dot(nq[k].transpose())));
    }
    out.moved = next;
    out.similarity = step * out.similarity;
    out.iterations = it + 1;
    out.used = static_cast<Eigen::Index>(abs_r.size());
    out.rms_mm = std::sqrt(sum2 / static_cast<double>(abs_r.size()));
    const bool converged = moved_by < o.tolerance_mm;
    const bool stalled = !converged && stall.stalls(out.rms_mm, o);
    if (converged || stalled) {
      if (!tukey && o.tukey_c > 0) {
        tukey = true;  // the Huber pose is the start the redescending phase needs
        stall = {};
        continue;
      }
      out.converged = converged;
      out.stalled = stalled;
      break;
    }
  }
  return out;
}

}  // namespace cranio
