// A CPD registration refined point to plane onto the fixed surface
// (refine_onto_surface), its correspondence map recomputed.
#include <cranio/registration.h>

#include "correspondence.h"

namespace cranio {

RegistrationResult refine_registration(RegistrationResult r, const Mesh& fixed, const SurfaceRefineOptions& o,
                                       const CpdOptions& cpd, SurfaceRefineResult* report) {
  if (o.max_iterations == 0) return r;
  const SurfaceRefineResult s = refine_onto_surface(r.moved, fixed, o);
  if (report) *report = s;
  r.moved = s.moved;
  r.similarity = s.similarity * r.similarity;
  r.transform = s.similarity.matrix() * r.transform;
  reg::correspondence(fixed.V, cpd, r);
  return r;
}

}  // namespace cranio
