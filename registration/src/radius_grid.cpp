// Uniform grid build: one counting sort of the points by cell.
#include "radius_grid.h"

#include <algorithm>
#include <cmath>

namespace cranio::reg {

RadiusGrid::RadiusGrid(const MatrixX3d& points, double radius) : radius2_(radius * radius) {
  const Eigen::RowVector3d lo = points.colwise().minCoeff(), hi = points.colwise().maxCoeff();
  const Eigen::RowVector3d extent = (hi - lo).cwiseMax(1e-12);
  // Cap the cell count at ~4 per point: a small radius needs few cells
  // anyway. The volume bound alone does not hold for flat sets (one extent
  // near zero), so cells also widen until the count is within the cap.
  const double n = static_cast<double>(points.rows());
  const double max_cells = 4.0 * n + 64.0;
  double cell_size = std::max({radius, std::cbrt(extent.prod() / (4.0 * n)), 1e-12 * extent.maxCoeff()});
  auto count = [&](double size) {
    return (std::floor(extent[0] / size) + 1) * (std::floor(extent[1] / size) + 1) * (std::floor(extent[2] / size) + 1);
  };
  while (count(cell_size) > max_cells) cell_size *= 1.25;
  inv_cell_ = 1.0 / cell_size;
  for (int a = 0; a < 3; ++a) {
    lo_[a] = lo[a];
    dims_[a] = static_cast<long>(std::floor(extent[a] * inv_cell_)) + 1;
  }
  const auto cells = static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]);
  std::vector<unsigned> of(static_cast<std::size_t>(points.rows()));
  start_.assign(cells + 1, 0);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const long c = (cell(points(i, 2), 2) * dims_[1] + cell(points(i, 1), 1)) * dims_[0] + cell(points(i, 0), 0);
    of[static_cast<std::size_t>(i)] = static_cast<unsigned>(c);
    ++start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  std::vector<unsigned> next(start_.begin(), start_.end() - 1);
  index_.resize(of.size());
  xs_.resize(of.size());
  ys_.resize(of.size());
  zs_.resize(of.size());
  for (std::size_t i = 0; i < of.size(); ++i) {
    const unsigned at = next[of[i]]++;
    const auto r = static_cast<Eigen::Index>(i);
    index_[at] = static_cast<unsigned>(i);
    xs_[at] = points(r, 0);
    ys_[at] = points(r, 1);
    zs_[at] = points(r, 2);
  }
}

}  // namespace cranio::reg
