// Umbrella-operator Laplacian smoothing, x <- x + lambda * (mean of
// neighbours - x), and Taubin's lambda/mu variant, which alternates a
// shrinking and an inflating step so that low frequencies keep their size
// (thesis formula 4.5 is the plain Laplacian). Boundary vertices stay fixed.
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <algorithm>

#include "surface_internal.h"

namespace cranio::surface_detail {

Mesh laplacian_smoothing(const Mesh& mesh, const SmoothingOptions& options) {
  const auto nv = static_cast<std::size_t>(mesh.V.rows());
  // Neighbour lists from the edges; an edge used by one face is a boundary edge.
  std::vector<std::pair<long long, int>> edges;
  edges.reserve(static_cast<std::size_t>(3 * mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const long long a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      edges.emplace_back(std::min(a, b) << 32 | std::max(a, b), 0);
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<int>> nbr(nv);
  std::vector<char> fixed(nv, 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    const int a = static_cast<int>(edges[i].first >> 32), b = static_cast<int>(edges[i].first & 0xFFFFFFFF);
    nbr[static_cast<std::size_t>(a)].push_back(b);
    nbr[static_cast<std::size_t>(b)].push_back(a);
    if (j - i == 1) fixed[static_cast<std::size_t>(a)] = fixed[static_cast<std::size_t>(b)] = 1;
    i = j;
  }
  Mesh out = mesh;
  MatrixX3d next = out.V;
  const int steps = options.method == SmoothingMethod::Taubin ? 2 * options.iterations : options.iterations;
  for (int it = 0; it < steps; ++it) {
    const double w = options.method == SmoothingMethod::Taubin && (it % 2 == 1) ? options.mu : options.lambda;
#pragma omp parallel for schedule(static)
    for (long vi = 0; vi < static_cast<long>(nv); ++vi) {
      const auto v = static_cast<std::size_t>(vi);
      if (fixed[v] || nbr[v].empty()) {
        next.row(vi) = out.V.row(vi);
        continue;
      }
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      for (int u : nbr[v]) mean += out.V.row(u);
      mean /= static_cast<double>(nbr[v].size());
      next.row(vi) = out.V.row(vi) + w * (mean - out.V.row(vi));
    }
    out.V.swap(next);
  }
  return out;
}

}  // namespace cranio::surface_detail
