// Private: a turn used by the automatic frame's mid-sagittal correction.
#pragma once

#include <cranio/core/mesh.h>

namespace cranio::compare_detail {

// The rotation about `centre` that turns `from` onto `to` (unit vectors).
Similarity turn_about(const Eigen::Vector3d& centre, const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace cranio::compare_detail
