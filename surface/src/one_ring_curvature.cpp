// Discrete one-ring curvature operators of Meyer, Desbrun, Schroeder & Barr
// (2003): the cotangent mean-curvature normal and the angle deficit, both
// over mixed Voronoi areas. Exact in the limit on smooth meshes, but noise of
// a few percent of the edge length swamps them; kept for comparison.
#include <cmath>
#include <numbers>

#include "surface_internal.h"

namespace cranio::surface_detail {

void one_ring_curvature(const Mesh& m, MeshFeatures& out) {
  const Eigen::Index nv = m.V.rows();
  MatrixX3d Hn = MatrixX3d::Zero(nv, 3);  // sum of cot weights times edge vectors
  Eigen::VectorXd angle_sum = Eigen::VectorXd::Zero(nv), area = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int id[3] = {m.F(f, 0), m.F(f, 1), m.F(f, 2)};
    const Eigen::Vector3d p[3] = {m.V.row(id[0]), m.V.row(id[1]), m.V.row(id[2])};
    const double tri = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (tri <= 0) continue;
    double ang[3], cot[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      ang[k] = std::atan2(u.cross(w).norm(), u.dot(w));
      cot[k] = u.dot(w) / u.cross(w).norm();
    }
    const bool obtuse = ang[0] > std::numbers::pi / 2 || ang[1] > std::numbers::pi / 2 || ang[2] > std::numbers::pi / 2;
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      // Edge (k, a) is opposite the angle at b, edge (k, b) opposite a.
      Hn.row(id[k]) += (cot[b] * (p[k] - p[a]) + cot[a] * (p[k] - p[b])).transpose();
      angle_sum(id[k]) += ang[k];
      if (!obtuse)
        area(id[k]) += ((p[k] - p[a]).squaredNorm() * cot[b] + (p[k] - p[b]).squaredNorm() * cot[a]) / 8.0;
      else
        area(id[k]) += ang[k] > std::numbers::pi / 2 ? tri / 2.0 : tri / 4.0;
    }
  }
  out.k1.setZero(nv);
  out.k2.setZero(nv);
  out.H.setZero(nv);
  out.K.setZero(nv);
  for (Eigen::Index v = 0; v < nv; ++v) {
    if (area(v) <= 0) continue;
    // |Hn| / (2 A) = 2 |H|; its direction agrees with the outward normal on
    // convex parts.
    const double H = 0.25 * Hn.row(v).dot(out.vertex_normals.row(v)) / area(v);
    const double K = (2.0 * std::numbers::pi - angle_sum(v)) / area(v);
    set_curvature(out, v, H, K);
  }
}

}  // namespace cranio::surface_detail
