// Face normals (thesis 3.7), vertex normals (3.8) and vertex areas (3.9).
#include "surface_internal.h"

namespace cranio::surface_detail {

void normals_and_areas(const Mesh& m, bool area_weighted, MeshFeatures& out) {
  const Eigen::Index nf = m.F.rows(), nv = m.V.rows();
  out.face_normals.setZero(nf, 3);
  out.vertex_normals.setZero(nv, 3);
  out.vertex_area.setZero(nv);
  out.total_area_mm2 = 0.0;
  for (Eigen::Index f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    // (A - C) x (B - C): the thesis's form; same direction as (B - A) x (C - A).
    const Eigen::Vector3d n = (a - c).cross(b - c);
    const double twice_area = n.norm();
    if (twice_area <= 0) continue;
    const Eigen::Vector3d unit = n / twice_area;
    out.face_normals.row(f) = unit.transpose();
    const double area = 0.5 * twice_area;
    out.total_area_mm2 += area;
    for (int k = 0; k < 3; ++k) {
      out.vertex_area(m.F(f, k)) += area / 3.0;
      out.vertex_normals.row(m.F(f, k)) += (area_weighted ? area : 1.0) * unit.transpose();
    }
  }
  for (Eigen::Index v = 0; v < nv; ++v) {
    const double len = out.vertex_normals.row(v).norm();
    if (len > 0) out.vertex_normals.row(v) /= len;
  }
}

}  // namespace cranio::surface_detail
