#include "member.h"

#include <cranio/core/error.h>
#include <cranio/core/mesh_info.h>
#include <cranio/surface.h>

#include <string>

namespace cranio::atlas_detail {
namespace {
// Fewer vertices than this cannot carry an atlas's per-vertex statistics.
constexpr Eigen::Index kMinVertices = 100;
}  // namespace

void check_member(const Mesh& m, const char* what) {
  if (m.F.rows() == 0 || m.V.rows() < kMinVertices)
    throw InputError(std::string(what) + " has too few vertices or no faces for an atlas", {{}, {}, {}, "member"});
  require_head_in_mm(m, "member");
}

Mesh prepared_member(const Mesh& m, const DecimationOptions& decimation) {
  Mesh out = decimate_mesh(m, decimation);  // unchanged below the target
  orient_outward(out);
  out.arrays.clear();
  out.colors.resize(0, 3);
  return out;
}

}  // namespace cranio::atlas_detail
