// Shared by the libFuzzer targets: the readers take paths, so each input is
// written to a scratch file first (in a per-process folder under the temp
// directory, so that parallel fuzzing jobs do not collide).
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace cranio::fuzz {

inline std::filesystem::path scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("cranio-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_scratch(const std::filesystem::path& path, const std::uint8_t* data,
                                           std::size_t size) {
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Splits an input into parts at a marker line, so that one input can stand
// for several files (a DICOM series). The seed script joins files the same way.
inline constexpr std::string_view kPartMarker = "\n--cranio-fuzz-part--\n";

inline std::vector<std::string_view> split_parts(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = all.find(kPartMarker, start);
    parts.push_back(all.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) break;
    start = at + kPartMarker.size();
  }
  return parts;
}

}  // namespace cranio::fuzz
