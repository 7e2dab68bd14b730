// Whole-file I/O. Atomic output: write to a temporary file beside the
// target, then rename; a failure at any point leaves the target as it was
// (absent or old).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace cranio {

// Calls write(tmp) with a temporary path in the target's folder, then renames
// tmp onto `target`. If write throws, tmp is removed and the error propagates.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

// Writes `contents` to `target` atomically.
void write_text_atomically(const std::filesystem::path& target, std::string_view contents);

// The whole file as bytes. Throws InputError naming the file if it cannot be read.
std::string read_file_bytes(const std::filesystem::path& path);

}  // namespace cranio
