// Private: the mid-sagittal correction of the automatic frame.
#pragma once

#include <cranio/core/mesh.h>

namespace cranio::compare_detail {

struct MidSagittal {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();      // of the symmetry plane, x >= 0
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       // of the surface points
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();  // on the fitted plane: half-way from centre to its mirror
  double rms_mm = 0.0;  // point-to-plane residual of the mirrored points on the surface
};

struct MidSagittalOptions {
  int cpd_points = 2000;     // mirrored points in the coarse rigid CPD
  int refine_points = 8000;  // mirrored points refined onto the surface
  double tukey_c = 4.685;    // biweight after Huber in the refinement (0: Huber alone)
};

// `head`: a surface roughly in LPS (mm). Mirrors it about its current
// sagittal plane (x = the centre's x) and fits the mirror onto the surface
// itself: rigid CPD of a sample, then point-to-surface refinement, robust so
// that an asymmetry (a flattening) does not pull it. R * S is then a
// reflection whose -1 eigenvector is the true plane normal.
MidSagittal mid_sagittal_plane(const Mesh& head, const MidSagittalOptions& options = {});

// The rotation about `centre` that turns `from` onto `to` (unit vectors).
Similarity turn_about(const Eigen::Vector3d& centre, const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace cranio::compare_detail
