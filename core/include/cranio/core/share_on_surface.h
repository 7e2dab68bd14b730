// How much of a point set lies on a surface: the registration quality
// figures of the atlas and of comparisons.
#pragma once

#include <cranio/core/closest_point.h>
#include <cranio/core/mesh.h>

namespace cranio {

// Distances of points to a surface, among the points the surface covers: a
// point whose closest point lies on an open rim is beyond the surface's
// edge (scans and vaults differ in how far they reach) and counts neither
// way.
struct SurfaceShare {
  Eigen::Index covered = 0;  // points whose closest point is not on a rim
  double share = 0.0;        // of those, the share within `limit`; 0 when none is covered
  double median_mm = 0.0;    // their median distance; 0 when none is covered
};
// `points`: #P x 3 in the surface's frame, mm.
SurfaceShare share_on_surface(const ClosestPoint& surface, const MatrixX3d& points, double limit_mm);

}  // namespace cranio
