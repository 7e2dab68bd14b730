#include <cranio/core/share_on_surface.h>

#include <algorithm>
#include <vector>

namespace cranio {

SurfaceShare share_on_surface(const ClosestPoint& surface, const MatrixX3d& points, double limit_mm) {
  SurfaceShare out;
  std::vector<double> d;
  d.reserve(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d p = points.row(i).transpose();
    const ClosestPoint::Hit h = surface.nearest(p);
    if (!h.on_boundary) d.push_back((h.point - p).norm());
  }
  out.covered = static_cast<Eigen::Index>(d.size());
  if (d.empty()) return out;
  out.share = static_cast<double>(std::count_if(d.begin(), d.end(), [&](double x) { return x <= limit_mm; })) /
              static_cast<double>(d.size());
  auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  out.median_mm = *mid;
  return out;
}

}  // namespace cranio
