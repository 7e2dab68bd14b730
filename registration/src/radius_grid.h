// Private: a uniform grid for fixed-radius neighbour queries, the truncated
// E-step's search while sigma is large. Each query scans nine contiguous
// runs of cell-sorted points, where a KD-tree descends to many small leaves
// for the hundreds of neighbours a wide Gaussian reaches.
#pragma once

#include <cranio/core/mesh.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cranio::reg {

class RadiusGrid {
 public:
  // Cells are at least `radius` wide (same units as `points`, #points x 3),
  // and widened so that the grid has at most about 4 cells per point.
  RadiusGrid(const MatrixX3d& points, double radius);

  // Calls f(index, squared distance) for every point within the radius of
  // q (3 coordinates). Thread-safe.
  template <class F>
  void for_each(const double* q, F&& f) const {
    const long cx = cell(q[0], 0), cy = cell(q[1], 1), cz = cell(q[2], 2);
    const long x0 = std::max(cx - 1, 0L), x1 = std::min(cx + 1, dims_[0] - 1);
    if (x0 > x1) return;
    for (long z = std::max(cz - 1, 0L); z <= std::min(cz + 1, dims_[2] - 1); ++z)
      for (long y = std::max(cy - 1, 0L); y <= std::min(cy + 1, dims_[1] - 1); ++y) {
        const long row = (z * dims_[1] + y) * dims_[0];
        const unsigned end = start_[static_cast<std::size_t>(row + x1 + 1)];
        for (unsigned i = start_[static_cast<std::size_t>(row + x0)]; i < end; ++i) {
          const double d0 = xs_[i] - q[0], d1 = ys_[i] - q[1], d2 = zs_[i] - q[2];
          const double d = d0 * d0 + d1 * d1 + d2 * d2;
          if (d <= radius2_) f(index_[i], d);
        }
      }
  }

 private:
  // Cell coordinate along axis a; may lie outside [0, dims) for queries.
  [[nodiscard]] long cell(double v, int a) const {
    const double c = std::floor((v - lo_[a]) * inv_cell_);
    return c < -1.0 ? -2L : c > static_cast<double>(dims_[a]) ? dims_[a] + 1 : static_cast<long>(c);
  }

  double radius2_ = 0.0, inv_cell_ = 1.0;
  double lo_[3] = {0, 0, 0};
  long dims_[3] = {1, 1, 1};
  std::vector<unsigned> start_;       // cells + 1 offsets into the sorted arrays
  std::vector<unsigned> index_;       // original row of each sorted point
  std::vector<double> xs_, ys_, zs_;  // sorted coordinates
};

}  // namespace cranio::reg
