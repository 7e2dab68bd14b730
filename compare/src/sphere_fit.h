// Private: the sphere that best fits a surface, the sector measure's centre.
#pragma once

#include <cranio/core/mesh.h>

#include <optional>

namespace cranio::compare_detail {

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mm, the surface's frame
  double radius = 0.0;                               // mm
};

// Algebraic least-squares sphere |p|^2 = 2 c.p + k over the face centroids,
// weighted by area, then again by the solid angle each face fills as seen
// from the first centre (so any sampling of one surface gives the same
// sphere, and a flattening pulls it in proportion to its depth). Empty when
// the surface is too flat or too small to fix one.
std::optional<Sphere> fit_sphere(const Mesh& surface);

}  // namespace cranio::compare_detail
