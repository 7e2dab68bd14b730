// Algebraic sphere fit. Why a sphere and not the area centroid: an open
// scan (a cut vault, a 3dMD capture without the base) moves its centroid
// towards what was captured (17 mm up on the bundled template), while the
// fitted sphere follows the curvature of what is there.
#include "sphere_fit.h"

#include <cranio/core/mesh_info.h>
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace cranio::compare_detail {
namespace {

struct Fit {
  Sphere sphere;
  double rms_mm = 0.0;  // weighted RMS distance of the face centroids from the origin used
};

// |p|^2 = 2 c.p + k over the face centroids, weighted by weight(a, b, c) of
// the face's corners (mm, the surface's frame), solved about `origin` for a
// well-scaled system.
template <class Weight>
std::optional<Fit> weighted_fit(const Mesh& m, const Eigen::Vector3d& origin, Weight weight) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  double total = 0.0, spread = 0.0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double w = weight(a, b, c);
    if (!(w > 0.0)) continue;
    const Eigen::Vector3d p = (a + b + c) / 3.0 - origin;
    const Eigen::Vector4d row(2.0 * p.x(), 2.0 * p.y(), 2.0 * p.z(), 1.0);
    A.noalias() += w * row * row.transpose();
    rhs += (w * p.squaredNorm()) * row;
    total += w;
    spread += w * p.squaredNorm();
  }
  if (!(total > 0.0)) return std::nullopt;
  const Eigen::Vector4d x = A.ldlt().solve(rhs);
  const double r2 = x(3) + x.head<3>().squaredNorm();
  if (!x.allFinite() || !(r2 > 0.0)) return std::nullopt;
  return Fit{{origin + x.head<3>(), std::sqrt(r2)}, std::sqrt(spread / total)};
}

}  // namespace

std::optional<Sphere> fit_sphere(const Mesh& m) {
  const auto area = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    return 0.5 * (b - a).cross(c - a).norm();
  };
  const Eigen::Vector3d origin = area_centroid(m);
  const std::optional<Fit> first = weighted_fit(m, origin, area);
  // A nearly flat patch (a cap of under about 20 degrees) fits a huge
  // sphere far away: no centre to see a head from.
  if (!first || first->sphere.radius > 4.0 * first->rms_mm) return std::nullopt;
  // Again, each face weighted by the solid angle it fills as seen from the
  // first centre (its cone's volume over the distance cubed): every
  // direction counts once, so the steep walls of a deep narrow flattening,
  // whose area grows with the square of its depth, gain no extra pull.
  const Eigen::Vector3d o = first->sphere.centre;
  const auto solid_angle = [&o](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d g = (a + b + c) / 3.0 - o;
    const double r = g.norm();
    return r > 0.0 ? std::max(0.0, (a - o).dot((b - o).cross(c - o))) / (r * r * r) : 0.0;
  };
  const std::optional<Fit> second = weighted_fit(m, origin, solid_angle);
  return second ? second->sphere : first->sphere;
}

}  // namespace cranio::compare_detail
