// orient_outward: the vertex farthest from the centroid lies on the convex
// hull, so the faces around it must face away from the centroid. This holds
// for open surfaces (3dMD scans, the neck cut) where a signed volume does not.
#include <cranio/surface.h>

namespace cranio {

void orient_outward(Mesh& mesh) {
  if (mesh.F.rows() == 0) return;
  const Eigen::RowVector3d c = mesh.V.colwise().mean();
  Eigen::Index far = 0;
  (mesh.V.rowwise() - c).rowwise().squaredNorm().maxCoeff(&far);
  double score = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (mesh.F(f, 0) != far && mesh.F(f, 1) != far && mesh.F(f, 2) != far) continue;
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), d = mesh.V.row(mesh.F(f, 2));
    score += (b - a).cross(d - a).dot(mesh.V.row(far) - c);
  }
  if (score < 0.0) flip_faces(mesh);
}

}  // namespace cranio
