// Point samples of a surface for fits that need fewer points than vertices.
#pragma once

#include <cranio/core/mesh.h>

namespace cranio {

// Every (rows / n)-th row of V, n rows in all (V itself when it has no more).
MatrixX3d subsample(const MatrixX3d& V, int n);

// The vertices that belong to a face: isolated scan points are not surface.
MatrixX3d surface_points(const Mesh& m);

}  // namespace cranio
