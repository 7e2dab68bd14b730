// orient_outward: the faces of a head surface face away from its inside.
// The cones from the centroid to the faces sum to the enclosed volume
// (3V = the surface integral of x.n); on a closed head, and on one open at
// the neck or behind a face, they are nearly all of one sign, and that sign
// decides. Only where they cancel (a nearly flat patch) the faces round the
// vertex farthest from the centroid decide: it lies on the convex hull. That
// vertex alone is not enough on a real head with neck: it may sit on the
// open rim of the cut, where its faces are edge-on to the centroid (a real
// T1 MRI skin came out inward by it).
#include <cranio/surface.h>

#include <cmath>

namespace cranio {
namespace {

// |sum of cone volumes| over the sum of their magnitudes at or above which
// the volume's sign decides (1 for a star-shaped surface; a head open at
// the neck stays above 0.9, a flat patch near 0).
constexpr double kDecisiveVolumeShare = 0.5;

double farthest_vertex_score(const Mesh& mesh, const Eigen::RowVector3d& c) {
  Eigen::Index far = 0;
  (mesh.V.rowwise() - c).rowwise().squaredNorm().maxCoeff(&far);
  double score = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (mesh.F(f, 0) != far && mesh.F(f, 1) != far && mesh.F(f, 2) != far) continue;
    const Eigen::RowVector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), d = mesh.V.row(mesh.F(f, 2));
    score += (b - a).cross(d - a).dot(mesh.V.row(far) - c);
  }
  return score;
}

}  // namespace

void orient_outward(Mesh& mesh) {
  if (mesh.F.rows() == 0) return;
  const Eigen::RowVector3d c = mesh.V.colwise().mean();
  double signed_sum = 0.0, magnitude = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = (mesh.V.row(mesh.F(f, 0)) - c).transpose();
    const Eigen::Vector3d b = (mesh.V.row(mesh.F(f, 1)) - c).transpose();
    const Eigen::Vector3d d = (mesh.V.row(mesh.F(f, 2)) - c).transpose();
    const double v = a.dot(b.cross(d));
    signed_sum += v;
    magnitude += std::abs(v);
  }
  const bool decisive = magnitude > 0.0 && std::abs(signed_sum) >= kDecisiveVolumeShare * magnitude;
  const double score = decisive ? signed_sum : farthest_vertex_score(mesh, c);
  if (score < 0.0) flip_faces(mesh);
}

}  // namespace cranio
