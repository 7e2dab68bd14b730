// Who can read a store (docs/conventions.md, "Who can read a store"): its
// folders are 0700 and its files 0600, or 2770 and 0660 with the group
// [atlas.store] group names. The mode is set on the store's folder when the
// store is made; every later folder and file follows that folder's mode, so
// that every writer of the store agrees without being told.
#pragma once

#include <cranio/atlas.h>

#include <filesystem>
#include <string>
#include <vector>

namespace cranio::atlas_detail {

// Makes the store's folder (missing parents with the default mode) with its
// access. Throws EnvironmentError (exit 6) naming the folder that cannot be
// made, the cause and a fix.
void make_store_root(const std::filesystem::path& store, const StoreOptions& s);

// A folder inside the store, and any missing folders between, with the
// store's folder mode (an existing folder is given it too).
void make_store_folder(const std::filesystem::path& dir, const std::filesystem::path& store);

// The store's mode for files (0600, or 0660 for a group store).
unsigned store_file_mode(const std::filesystem::path& store);

// The file takes the store's file mode.
void protect_store_file(const std::filesystem::path& file, const std::filesystem::path& store);

// Paths under the store (relative) that users other than its owner and
// group can read or enter.
std::vector<std::string> open_to_others(const std::filesystem::path& store);

}  // namespace cranio::atlas_detail
