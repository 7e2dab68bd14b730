// Private: structure check of legacy VTK POLYDATA before VTK reads it.
#pragma once

#include <filesystem>
#include <string>

namespace cranio::io {

// Throws InputError naming the block when counts, sizes or indices are
// inconsistent (VTK's own reader crashes on some of them).
void check_legacy_polydata(const std::string& bytes, const std::filesystem::path& path);

}  // namespace cranio::io
