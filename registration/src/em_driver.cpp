// The E-step dispatch of the EM driver (em_driver.h).
#include "em_driver.h"

#include <algorithm>
#include <memory>
#include <vector>

namespace cranio::reg {
namespace {

// Neighbours per point above which the truncated E-step searches a uniform
// grid instead of the KD-tree (measured: the grid is faster from a few dozen).
constexpr double kGridNeighbours = 32.0;
// Moved points whose neighbour counts are sampled to choose the E-step.
constexpr Eigen::Index kNeighbourSamples = 48;
// Above this share of the fixed points within reach per moved point, the
// dense E-step is as cheap as the truncated one and exact.
constexpr double kDenseShare = 0.2;
// on_fixed_points: moved points sampled, and the share of the floor's sigma
// below which their median nearest-fixed distance means a copy.
constexpr Eigen::Index kCopySamples = 512;
constexpr double kCopyShare = 0.1;

}  // namespace

bool on_fixed_points(const MatrixX3d& X, const KdTree* tree, const MatrixX3d& TY, double floor2) {
  std::unique_ptr<KdTree> own;
  if (!tree) tree = (own = std::make_unique<KdTree>(X)).get();
  const Eigen::Index stride = std::max<Eigen::Index>(1, TY.rows() / kCopySamples);
  std::vector<double> d2;
  for (Eigen::Index m = 0; m < TY.rows(); m += stride) {
    const double q[3] = {TY(m, 0), TY(m, 1), TY(m, 2)};
    d2.push_back(tree->nearest(q).second);
  }
  std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(d2.size() / 2), d2.end());
  return d2[d2.size() / 2] < kCopyShare * kCopyShare * floor2;
}

EStep estep(const MatrixX3d& X, const KdTree* tree, const MatrixX3d& TY, double sigma2, const CpdOptions& o) {
  if (!o.acceleration.enabled || !tree) return estep_dense(X, TY, sigma2, o.outlier_weight);
  const double r2 = 2.0 * sigma2 * std::log(1.0 / o.acceleration.truncation);
  const Eigen::Index stride = std::max<Eigen::Index>(1, TY.rows() / kNeighbourSamples);
  std::vector<std::pair<unsigned, double>> found;
  double count = 0, samples = 0;
  for (Eigen::Index m = 0; m < TY.rows(); m += stride, ++samples) {
    const double q[3] = {TY(m, 0), TY(m, 1), TY(m, 2)};
    tree->radius(q, r2, found);
    count += static_cast<double>(found.size());
  }
  if (count / samples > kDenseShare * static_cast<double>(X.rows()))
    return estep_dense(X, TY, sigma2, o.outlier_weight);
  const double per_point = count / samples;
  return estep_truncated(X, *tree, TY, sigma2, o.outlier_weight, o.acceleration.truncation,
                         per_point * static_cast<double>(TY.rows()), per_point > kGridNeighbours);
}

}  // namespace cranio::reg
