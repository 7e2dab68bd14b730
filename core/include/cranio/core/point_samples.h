// Private: point samples of a surface for the automatic frame's fits.
#pragma once

#include <cranio/core/mesh.h>

namespace cranio::compare_detail {

// Every (rows / n)-th row of V, n rows in all (V itself when it has no more).
MatrixX3d subsample(const MatrixX3d& V, int n);

// The vertices that belong to a face: isolated scan points are not surface.
MatrixX3d surface_points(const Mesh& m);

}  // namespace cranio::compare_detail
