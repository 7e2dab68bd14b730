// Mirror-symmetry plane of a roughly placed head (registration.h).
#include <cranio/core/closest_point.h>
#include <cranio/core/point_samples.h>
#include <cranio/registration.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace cranio {

MirrorPlane mirror_plane(const Mesh& head, const MirrorPlaneOptions& o) {
  MirrorPlane out;
  const MatrixX3d P = surface_points(head);
  out.centre = P.colwise().mean().transpose();
  const auto mirrored = [&](MatrixX3d M) {
    M.col(0) = 2.0 * out.centre.x() - M.col(0).array();
    return M;
  };
  // CPD gets the mirror within about its sigma; the surface refinement
  // then fits it independently of the sampling (mirrored vertices do not
  // fall on vertices) and gives asymmetric regions no pull.
  const MatrixX3d coarse = subsample(P, o.cpd_points);
  const Similarity fit = register_cpd(mirrored(coarse), coarse, o.cpd).similarity;
  // At least 1 here: refine_onto_surface rejects a bad count with the reason.
  const ClosestPoint closest(head, static_cast<std::size_t>(std::max(o.refine.closest_point_candidates, 1)));
  const SurfaceRefineResult refined =
      refine_onto_surface(fit.apply(mirrored(subsample(P, o.refine_points))), head, closest, o.refine);
  out.rms_mm = refined.rms_mm;
  // The mirror of the centre (its own mirror about x = centre.x) moved by
  // both fits; the plane passes half-way.
  out.plane_point = 0.5 * (out.centre + refined.similarity.apply(fit.apply(out.centre)));
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 0) = -1.0;
  const Eigen::Matrix3d reflection = refined.similarity.R * fit.R * S;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (reflection + reflection.transpose()));
  out.normal = es.eigenvectors().col(0);  // eigenvalue -1
  if (out.normal.x() < 0) out.normal = -out.normal;
  return out;
}

}  // namespace cranio
