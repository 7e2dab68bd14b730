// Private: unoriented normals of a point set from local principal axes.
#pragma once

#include <cranio/core/mesh.h>

namespace cranio::reg {

// #P x 3 unit normals: for each point, the direction of least spread of its
// `neighbours` nearest points (itself included). Sign arbitrary.
MatrixX3d point_normals(const MatrixX3d& P, int neighbours = 12);

}  // namespace cranio::reg
