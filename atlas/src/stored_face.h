// Private: the store's face policy (meta rows 'face' and 'face_cut') and
// the cut applied to a surface before it is stored and merged.
#pragma once

#include <cranio/atlas.h>
#include <sqlite3.h>

#include <string>

#include "catalog.h"

namespace cranio::atlas_detail {

// Writes the policy into a new catalog; false when SQLite fails.
bool record_face_policy(sqlite3* db, bool keep_face, const AtlasOptions& options);

// The surface without its face when the store cuts faces. Throws
// InputError when the store was made with other face-cut parameters.
Mesh surface_to_store(Catalog& c, const Mesh& surface, const AtlasOptions& options, const std::string& source,
                      StoredFace& report);

}  // namespace cranio::atlas_detail
