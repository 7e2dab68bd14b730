// Structure check of legacy VTK POLYDATA files before VTK parses them:
// VTK's reader trusts the cell counts and reads past its buffers on a file
// such as "POLYGONS 1 4" followed by "100000 0 1 2" (a segmentation fault).
// Checked: the POINTS block fits the file; each cell block (format 3: one
// count then the indices; format 5: OFFSETS and CONNECTIVITY) is consistent
// and its indices lie within the points. Attribute data is left to VTK.
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "io_common.h"
#include "vtk_legacy_check.h"

namespace cranio::io {
namespace {

class Scanner {
 public:
  Scanner(const std::string& bytes, const std::filesystem::path& path, bool binary)
      : b_(bytes), path_(path), binary_(binary) {}

  // Next whitespace-separated word; empty at the end.
  std::string word() {
    while (pos_ < b_.size() && std::isspace(static_cast<unsigned char>(b_[pos_]))) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < b_.size() && !std::isspace(static_cast<unsigned char>(b_[pos_]))) ++pos_;
    return b_.substr(start, pos_ - start);
  }
  long long integer(const std::string& what) {
    const std::string w = word();
    long long v = 0;
    const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || p != w.data() + w.size()) fail(path_, what, "expected a whole number, found '" + w + "'");
    return v;
  }
  // Skips one line's rest (after a keyword line) so binary data starts next.
  void end_line() {
    while (pos_ < b_.size() && b_[pos_] != '\n') ++pos_;
    if (pos_ < b_.size()) ++pos_;
  }
  // n values of `bytes_each` bytes (binary) or n words (ASCII); returns them
  // as integers when `want` is set (int32/int64 big-endian in binary files).
  void values(long long n, int bytes_each, const std::string& what, std::vector<long long>* want) {
    if (n < 0) fail(path_, what, "negative count");
    if (binary_) {
      end_line();
      const auto size = static_cast<unsigned long long>(n) * static_cast<unsigned long long>(bytes_each);
      if (size > b_.size() - pos_) fail(path_, what, "file is truncated (the block needs more bytes)");
      if (want) {
        want->resize(static_cast<std::size_t>(n));
        for (long long i = 0; i < n; ++i) {
          std::uint64_t v = 0;
          for (int k = 0; k < bytes_each; ++k)
            v = (v << 8) | static_cast<unsigned char>(b_[pos_ + static_cast<std::size_t>(i * bytes_each + k)]);
          (*want)[static_cast<std::size_t>(i)] =
              bytes_each == 4 ? static_cast<std::int32_t>(v) : static_cast<long long>(static_cast<std::int64_t>(v));
        }
      }
      pos_ += static_cast<std::size_t>(size);
      return;
    }
    if (static_cast<unsigned long long>(n) > b_.size() - pos_) fail(path_, what, "file is truncated (too few values)");
    if (want) want->resize(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i) {
      if (want)
        (*want)[static_cast<std::size_t>(i)] = integer(what);
      else if (word().empty())
        fail(path_, what, "file is truncated (too few values)");
    }
  }
  void seek(std::size_t pos) { pos_ = pos; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  const std::string& b_;
  const std::filesystem::path& path_;
  bool binary_;
  std::size_t pos_ = 0;
};

int type_size(const std::string& type) {
  if (type == "float" || type == "int" || type == "unsigned_int" || type == "vtktypeint32") return 4;
  if (type == "double" || type == "long" || type == "unsigned_long" || type == "vtktypeint64" || type == "vtkIdType")
    return 8;
  if (type == "short" || type == "unsigned_short") return 2;
  if (type == "char" || type == "unsigned_char" || type == "bit") return 1;
  return 0;
}

void check_index(long long idx, long long points, const Scanner& s, const std::string& what) {
  if (idx < 0 || idx >= points)
    fail(s.path(), what, "vertex index " + std::to_string(idx) + " outside the " + std::to_string(points) + " points");
}

// Format 3: n cells in `size` integers, each a count and that many indices.
void check_counted_cells(Scanner& s, const std::string& kind, long long n, long long size, long long points) {
  std::vector<long long> v;
  s.values(size, 4, kind, &v);
  std::size_t at = 0;
  for (long long c = 0; c < n; ++c) {
    if (at >= v.size()) fail(s.path(), kind, "holds fewer values than its " + std::to_string(n) + " cells need");
    const long long k = v[at++];
    if (k < 0 || static_cast<unsigned long long>(k) > v.size() - at)
      fail(s.path(), kind + " cell " + std::to_string(c),
           "announces " + std::to_string(k) + " points, beyond the block");
    for (long long j = 0; j < k; ++j) check_index(v[at++], points, s, kind + " cell " + std::to_string(c));
  }
  if (at != v.size()) fail(s.path(), kind, "size " + std::to_string(size) + " does not match its cells");
}

// Format 5: "KIND n+1 m", then OFFSETS (n+1 values) and CONNECTIVITY (m).
void check_offset_cells(Scanner& s, const std::string& kind, long long offsets, long long m, long long points) {
  if (s.word() != "OFFSETS") fail(s.path(), kind, "expected OFFSETS");
  const int os = type_size(s.word());
  if (os != 4 && os != 8) fail(s.path(), kind, "unsupported OFFSETS type");
  std::vector<long long> off, con;
  s.values(offsets, os, kind + " OFFSETS", &off);
  if (s.word() != "CONNECTIVITY") fail(s.path(), kind, "expected CONNECTIVITY");
  const int cs = type_size(s.word());
  if (cs != 4 && cs != 8) fail(s.path(), kind, "unsupported CONNECTIVITY type");
  s.values(m, cs, kind + " CONNECTIVITY", &con);
  for (std::size_t i = 0; i < off.size(); ++i)
    if (off[i] < 0 || off[i] > m || (i > 0 && off[i] < off[i - 1]) || (i == 0 && off[i] != 0))
      fail(s.path(), kind + " OFFSETS", "offsets are not ascending from 0 to " + std::to_string(m));
  if (!off.empty() && off.back() != m)
    fail(s.path(), kind + " OFFSETS", "the last offset is not the connectivity size");
  for (long long idx : con) check_index(idx, points, s, kind + " CONNECTIVITY");
}

}  // namespace

void check_legacy_polydata(const std::string& bytes, const std::filesystem::path& path) {
  // Header: version line, title line, ASCII|BINARY, DATASET POLYDATA.
  std::istringstream head(bytes.substr(0, std::min<std::size_t>(bytes.size(), 1024)));
  std::string line;
  std::getline(head, line);  // "# vtk DataFile Version 3.0" (or 4.x, 5.1)
  const std::size_t v = line.find("Version");
  const bool offsets_format = v != std::string::npos && std::atof(line.c_str() + v + 7) >= 5.0;
  std::getline(head, line);
  std::string mode;
  head >> mode;
  const bool binary = mode == "BINARY";
  if (!binary && mode != "ASCII") fail(path, "header", "third line must be ASCII or BINARY");
  if (bytes.find("DATASET POLYDATA") == std::string::npos)
    fail(path, "header", "legacy VTK file does not hold POLYDATA", "convert it to a surface first");
  // Dataset-level FIELD data (VTK writes the frame there) may precede the
  // points: start at the POINTS keyword.
  const std::size_t at = bytes.find("\nPOINTS ");
  if (at == std::string::npos) fail(path, "POINTS", "no POINTS block");
  Scanner s(bytes, path, binary);
  s.seek(at + 1);
  long long points = -1;
  for (std::string w = s.word(); !w.empty(); w = s.word()) {
    if (w == "POINTS") {
      points = s.integer("POINTS");
      const int ts = type_size(s.word());
      if (ts == 0) fail(path, "POINTS", "unknown coordinate type");
      s.values(3 * points, ts, "POINTS", nullptr);
    } else if (w == "VERTICES" || w == "LINES" || w == "POLYGONS" || w == "TRIANGLE_STRIPS") {
      if (points < 0) fail(path, w, "cells before POINTS");
      const long long n = s.integer(w), size = s.integer(w);
      if (n < 0 || size < 0) fail(path, w, "negative cell count or size");
      if (offsets_format)
        check_offset_cells(s, w, n, size, points);
      else
        check_counted_cells(s, w, n, size, points);
    } else if (w == "POINT_DATA" || w == "CELL_DATA" || w == "FIELD" || w == "METADATA") {
      return;  // attributes: VTK checks them against the counts above
    }
  }
}

}  // namespace cranio::io
