// The correspondence map of a registration (correspondence.h).
#include "correspondence.h"

#include <cranio/core/kd_tree.h>

#include <algorithm>
#include <cmath>

#include "estep.h"

namespace cranio::reg {

void correspondence(const MatrixX3d& fixed, const CpdOptions& o, RegistrationResult& result) {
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
                                              o.outlier_weight, o.acceleration.truncation);
  }
}

}  // namespace cranio::reg
