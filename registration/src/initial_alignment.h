// Private: coarse pose before CPD, in normalised coordinates.
#pragma once

#include <cranio/registration.h>

#include "mstep.h"

namespace cranio::reg {

// Returns the rigid start (R, t, s = 1) mapping Y onto X. Both sets are
// already centred and scaled to unit RMS radius, so Centroid is identity.
RigidParams initial_alignment(const MatrixX3d& Y, const MatrixX3d& X, InitialAlignment mode);

}  // namespace cranio::reg
