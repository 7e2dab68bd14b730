// Private: size check of VTK XML PolyData (.vtp) before VTK reads it.
#pragma once

#include <filesystem>
#include <string>

namespace cranio::io {

// Throws InputError when the counts a .vtp declares (Piece sizes, the
// block headers of binary and compressed arrays) cannot fit the file: VTK
// allocates what they say before it reads, so a 3 kB file asked for 5 GB.
void check_vtp_sizes(const std::string& bytes, const std::filesystem::path& path);

}  // namespace cranio::io
