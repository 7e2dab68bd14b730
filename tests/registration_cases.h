// Registration test and benchmark cases with exact ground truth.
#pragma once

#include <cranio/core.h>
#include <cranio/fixtures.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

namespace cranio::test {

// Angle of R_est^T R_true in degrees.
inline double rotation_error_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

// A smooth displacement field, like growth or a bulge: a few Gaussian bumps
// of width 30-50 mm pushing the surface in or out along the direction from
// the centroid, scaled so that the largest displacement is `max_mm`.
// Displacements across the surface rather than along it, so the true
// position of every point is recoverable from shape.
inline MatrixX3d smooth_displacement(const MatrixX3d& P, double max_mm, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Eigen::Index> pick(0, P.rows() - 1);
  const Eigen::RowVector3d c = P.colwise().mean();
  Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(P.rows());
  for (int b = 0; b < 6; ++b) {
    const Eigen::RowVector3d centre = P.row(pick(rng));
    const double width = 30.0 + 10.0 * (b % 3), sign = (b % 2) ? 1.0 : -1.0;
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      amplitude(i) += sign * std::exp(-(P.row(i) - centre).squaredNorm() / (2 * width * width));
  }
  MatrixX3d D(P.rows(), 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) D.row(i) = amplitude(i) * (P.row(i) - c).normalized();
  return D * (max_mm / D.rowwise().norm().maxCoeff());
}

}  // namespace cranio::test
