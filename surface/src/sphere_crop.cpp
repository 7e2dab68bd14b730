// Cropping to a ball: whole faces only (no cut), as a region of interest
// for fitting rather than an edit the user sees.
#include <cranio/core/error.h>
#include <cranio/surface.h>

#include "mesh_topology.h"

namespace cranio {

Mesh faces_within_ball(const Mesh& mesh, const Eigen::Vector3d& centre, double radius) {
  if (!centre.allFinite() || !(radius >= 0.0))
    throw InputError("the crop ball needs a finite centre and a non-negative radius", {{}, {}, "crop ball"});
  const double r2 = radius * radius;
  std::vector<char> keep(static_cast<std::size_t>(mesh.F.rows()), 1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if ((mesh.V.row(mesh.F(f, k)).transpose() - centre).squaredNorm() > r2) keep[static_cast<std::size_t>(f)] = 0;
  return surface_detail::submesh(mesh, keep);
}

}  // namespace cranio
