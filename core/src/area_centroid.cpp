// Area-weighted centroid of a triangle mesh.
#include <cranio/core/mesh_info.h>

namespace cranio {

Eigen::Vector3d area_centroid(const Mesh& m, double* area) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), d = m.V.row(m.F(f, 2));
    const double af = 0.5 * (b - a).cross(d - a).norm();
    c += af * (a + b + d) / 3.0;
    total += af;
  }
  if (area != nullptr) *area = total;
  return total > 0.0 ? Eigen::Vector3d(c / total) : c;
}

}  // namespace cranio
