// Coarse-to-fine helpers (levels.h).
#include "levels.h"

#include <cranio/core/kd_tree.h>

#include <cmath>
#include <random>

namespace cranio::reg {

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

std::vector<std::pair<Eigen::Index, Eigen::Index>> level_sizes(Eigen::Index N, Eigen::Index M, const CpdOptions& o) {
  if (!o.acceleration.enabled) return {{N, M}};
  std::vector<double> n{static_cast<double>(std::max(N, M))};
  while (n.front() / o.acceleration.level_factor >= o.acceleration.coarse_points)
    n.insert(n.begin(), n.front() / o.acceleration.level_factor);
  if (n.front() > 2.0 * o.acceleration.coarse_points) n.insert(n.begin(), o.acceleration.coarse_points);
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

double mean_spacing(const MatrixX3d& P) {
  const KdTree tree(P);
  const Eigen::Index stride = std::max<Eigen::Index>(1, P.rows() / kSpacingSamples);
  double sum = 0.0;
  int n = 0;
  for (Eigen::Index i = 0; i < P.rows(); i += stride, ++n) sum += std::sqrt(tree.nearest_other(P.row(i).data()));
  return sum / n;
}

}  // namespace cranio::reg
