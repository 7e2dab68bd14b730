// What an add killed with -9 leaves in a store, and its removal by the next
// add (docs/atlas.md, "Atomic updates").
#pragma once

#include <string>

#include "catalog.h"

namespace cranio::atlas_detail {

// The temporary name of a file an add stages in `dir` until its commit:
// ".incoming-<host>-<pid>-<random><ext>", so that a later add can tell
// whether the process that staged it still runs.
std::string staging_name(const std::string& ext);

// Removes the staged files of processes of this host that no longer run
// (also the half-written temporaries write_mesh makes of them),
// and revision files older than their bin's current revision (an add
// killed between its commit and the removal of the revision it replaced).
// Staged files of other hosts (a store on a shared file system) are left
// to their own host. Returns the number of files removed.
int remove_add_leftovers(Catalog& c, const std::string& folder);

}  // namespace cranio::atlas_detail
