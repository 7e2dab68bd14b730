// Algebraic sphere fit. Why a sphere and not the area centroid: an open
// scan (a cut vault, a 3dMD capture without the base) moves its centroid
// towards what was captured (17 mm up on the bundled template), while the
// fitted sphere follows the curvature of what is there.
#include "sphere_fit.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace cranio::compare_detail {

std::optional<Sphere> fit_sphere(const Mesh& m) {
  // Centred on the area centroid first, for a well-scaled system.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double w = 0.5 * (b - a).cross(c - a).norm();
    mean += w * (a + b + c) / 3.0;
    area += w;
  }
  if (!(area > 0.0)) return std::nullopt;
  mean /= area;
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  double spread = 0.0;  // area-weighted mean squared distance from the centroid, mm^2
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const double w = 0.5 * (b - a).cross(c - a).norm();
    const Eigen::Vector3d p = (a + b + c) / 3.0 - mean;
    const Eigen::Vector4d row(2.0 * p.x(), 2.0 * p.y(), 2.0 * p.z(), 1.0);
    A.noalias() += w * row * row.transpose();
    rhs += (w * p.squaredNorm()) * row;
    spread += w * p.squaredNorm();
  }
  spread /= area;
  const Eigen::Vector4d x = A.ldlt().solve(rhs);
  Sphere s;
  s.centre = mean + x.head<3>();
  const double r2 = x(3) + x.head<3>().squaredNorm();
  if (!x.allFinite() || !(r2 > 0.0)) return std::nullopt;
  s.radius = std::sqrt(r2);
  // A nearly flat patch (a cap of under about 20 degrees) fits a huge
  // sphere far away: no centre to see a head from.
  if (s.radius > 4.0 * std::sqrt(spread)) return std::nullopt;
  return s;
}

}  // namespace cranio::compare_detail
