// The one plausibility check of "a head in millimetres", shared by every
// stage that takes a head surface (comparison, atlas).
#include <cranio/core/error.h>
#include <cranio/core/mesh_info.h>

namespace cranio {

void require_head_in_mm(const Mesh& m, const std::string& role, const HeadSizeLimits& limits) {
  if (m.V.rows() == 0) throw InputError("surface has no vertices", {{}, {}, {}, role}, "give a head surface");
  if (!m.V.allFinite())
    throw InputError("surface has NaN or infinite coordinates", {{}, {}, {}, role}, "repair or re-export the mesh");
  const double diag = (m.V.colwise().maxCoeff() - m.V.colwise().minCoeff()).norm();
  if (diag < limits.min_diagonal_mm || diag > limits.max_diagonal_mm)
    throw InputError(
        "surface is " + std::to_string(diag) + " mm across its bounding box: not a head in millimetres (100-400 mm)",
        {{}, {}, {}, role},
        diag < limits.min_diagonal_mm ? "it is probably in metres or cm: convert it to mm" : "check its units");
}

}  // namespace cranio
