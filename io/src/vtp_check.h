// Private: size check of VTK XML PolyData (.vtp) before VTK reads it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace cranio::io {

// Throws InputError when the counts a .vtp declares (Piece sizes, the
// block headers of binary and compressed arrays) cannot fit the file: VTK
// allocates what they say before it reads, so a 3 kB file asked for 5 GB.
void check_vtp_sizes(const std::string& bytes, const std::filesystem::path& path);

namespace vtp {
struct Layout;
}
// Called by check_vtp_sizes: string arrays in raw appended data hold no more
// strings than their section's counts give room for (vtp_strings.cpp).
void check_vtp_strings(const std::string& bytes, std::size_t xml_end, std::optional<std::size_t> appended, bool base64,
                       const vtp::Layout& layout, const std::filesystem::path& path);

}  // namespace cranio::io
