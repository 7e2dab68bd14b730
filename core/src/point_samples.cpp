#include <cranio/core/point_samples.h>

#include <algorithm>
#include <vector>

namespace cranio {

MatrixX3d subsample(const MatrixX3d& V, int n) {
  if (V.rows() <= n) return V;
  MatrixX3d out(n, 3);
  const double step = static_cast<double>(V.rows()) / n;
  for (int i = 0; i < n; ++i) out.row(i) = V.row(static_cast<Eigen::Index>(i * step));
  return out;
}

MatrixX3d surface_points(const Mesh& m) {
  std::vector<char> used(static_cast<std::size_t>(m.V.rows()), 0);
  for (Eigen::Index i = 0; i < m.F.size(); ++i) used[static_cast<std::size_t>(m.F.data()[i])] = 1;
  MatrixX3d out(std::count(used.begin(), used.end(), 1), 3);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (used[static_cast<std::size_t>(i)]) out.row(k++) = m.V.row(i);
  return out;
}

}  // namespace cranio
