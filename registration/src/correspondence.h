// Private: the correspondence map of a registration (thesis 3.2).
#pragma once

#include <cranio/registration.h>

namespace cranio::reg {

// Fills result.correspondence, match_distance and rms from result.moved
// (mm, the fixed set's frame) against `fixed` (#fixed x 3): with equal
// isotropic Gaussians the largest posterior for x_n belongs to the nearest
// moved point. With o.posterior_points also result.posterior_points.
void correspondence(const MatrixX3d& fixed, const CpdOptions& o, RegistrationResult& result);

}  // namespace cranio::reg
