// Private: the mid-sagittal correction of the automatic frame.
#pragma once

#include <cranio/core/mesh.h>

namespace cranio::compare_detail {

struct MidSagittal {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // of the symmetry plane, x >= 0
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // of the points
  double rms_mm = 0.0;                                // mirrored points onto themselves
};

// `points`: a head roughly in LPS (#points x 3, mm). Mirrors them about
// their current sagittal plane and registers the mirror onto them (rigid
// CPD): R * S is a reflection whose -1 eigenvector is the true plane normal.
MidSagittal mid_sagittal_plane(const MatrixX3d& points);

// The rotation about `centre` that turns `from` onto `to` (unit vectors).
Similarity turn_about(const Eigen::Vector3d& centre, const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace cranio::compare_detail
