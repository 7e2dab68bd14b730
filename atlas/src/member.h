// Shared by the merge and the second pass: how a member surface is checked
// and prepared before it is registered.
#pragma once

#include <cranio/atlas.h>
#include <cranio/core/mesh.h>

namespace cranio::atlas_detail {

// Throws InputError (role "member") for a surface that cannot carry an
// atlas's per-vertex statistics or is not a head in mm. `what` names it.
void check_member(const Mesh& m, const char* what);

// Decimated as `decimation` says (no target: kept), faces outward, arrays dropped.
Mesh prepared_member(const Mesh& m, const DecimationOptions& decimation);

// The quality gate's figures for a member registered onto `atlas`: its
// registered points `moved` (#points x 3, atlas frame, mm), the
// registration's RMS (mm) and rotation (degrees).
MemberQuality member_quality(const Atlas& atlas, const MatrixX3d& moved, double rms_mm, double rotation_deg,
                             const AtlasOptions& options);

}  // namespace cranio::atlas_detail
