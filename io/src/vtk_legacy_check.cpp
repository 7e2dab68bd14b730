// Structure check of legacy VTK POLYDATA files before VTK parses them:
// VTK's reader trusts the cell counts and reads past its buffers on a file
// such as "POLYGONS 1 4" followed by "100000 0 1 2" (a segmentation fault).
// Checked: the POINTS block fits the file; each cell block (format 3: one
// count then the indices; format 5: OFFSETS and CONNECTIVITY) is consistent
// and its indices lie within the points; every FIELD and attribute block
// (SCALARS, VECTORS, NORMALS, ...) has a known type and fits the file (VTK
// crashed on a FIELD array of an unknown type); any other block is refused.
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string_view>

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
  // n strings of a string array: one per line (ASCII), or each with
  // VTK's length prefix (binary: the top two bits of the first byte give
  // the prefix's size, 1, 2, 4 or 8 bytes, big-endian).
  void strings(long long n, const std::string& what) {
    if (n < 0 || static_cast<unsigned long long>(n) > b_.size() - pos_) fail(path_, what, "file is truncated");
    end_line();
    for (long long i = 0; i < n; ++i) {
      if (pos_ >= b_.size()) fail(path_, what, "file is truncated (too few strings)");
      if (!binary_) {
        end_line();
        continue;
      }
      const auto first = static_cast<unsigned char>(b_[pos_]);
      const std::size_t prefix = first >= 0xC0 ? 1 : first >= 0x80 ? 2 : first >= 0x40 ? 4 : 8;
      if (prefix > b_.size() - pos_) fail(path_, what, "file is truncated (string length)");
      std::uint64_t len = first & 0x3F;
      for (std::size_t k = 1; k < prefix; ++k) len = (len << 8) | static_cast<unsigned char>(b_[pos_ + k]);
      pos_ += prefix;
      if (len > b_.size() - pos_) fail(path_, what, "file is truncated (a string runs past the end)");
      pos_ += static_cast<std::size_t>(len);
    }
  }
  void seek(std::size_t pos) { pos_ = pos; }
  [[nodiscard]] std::size_t position() const { return pos_; }
  [[nodiscard]] bool at_end() const { return pos_ >= b_.size(); }
  [[nodiscard]] bool peek_binary() const { return binary_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::string_view bytes() const { return b_; }

 private:
  const std::string& b_;
  const std::filesystem::path& path_;
  bool binary_;
  std::size_t pos_ = 0;
};

int type_size(const std::string& type) {
  if (type == "float" || type == "int" || type == "unsigned_int" || type == "vtktypeint32" || type == "vtktypeuint32")
    return 4;
  if (type == "double" || type == "long" || type == "unsigned_long" || type == "long_long" ||
      type == "unsigned_long_long" || type == "vtktypeint64" || type == "vtktypeuint64" || type == "vtkIdType")
    return 8;
  if (type == "short" || type == "unsigned_short") return 2;
  if (type == "char" || type == "signed_char" || type == "unsigned_char" || type == "bit") return 1;
  return 0;
}

// n values of the named type: numbers, or strings.
void check_typed_values(Scanner& s, long long n, const std::string& type, const std::string& what) {
  if (type == "string" || type == "utf8_string") {
    s.strings(n, what);
    return;
  }
  const int ts = type_size(type);
  if (ts == 0) fail(s.path(), what, "unknown data type '" + type + "'");
  s.values(n, ts, what, nullptr);
}

long long count_word(Scanner& s, const std::string& what) {
  const long long n = s.integer(what);
  if (n < 0) fail(s.path(), what, "negative count");
  return n;
}

void skip_metadata(Scanner& s);

// VTK reads an optional METADATA block after every array.
void skip_array_metadata(Scanner& s) {
  const std::size_t back = s.position();
  if (s.word() == "METADATA")
    skip_metadata(s);
  else
    s.seek(back);
}

// "FIELD name k", then k arrays of "name components tuples type" and values.
void check_field(Scanner& s, const std::string& where) {
  (void)s.word();  // the field's name
  const long long arrays = count_word(s, where + " FIELD");
  for (long long a = 0; a < arrays; ++a) {
    const std::string name = s.word();
    if (name.empty()) fail(s.path(), where + " FIELD", "file is truncated (fewer arrays than announced)");
    const std::string what = where + " FIELD array " + name;
    const long long components = count_word(s, what), tuples = count_word(s, what);
    if (components == 0 || (tuples > 0 && components > (1LL << 40) / tuples)) fail(s.path(), what, "implausible size");
    check_typed_values(s, components * tuples, s.word(), what);
    skip_array_metadata(s);
  }
}

// One attribute block of POINT_DATA / CELL_DATA with n tuples; the keyword
// is read. Returns false for a keyword that is not an attribute block.
bool check_attribute(Scanner& s, const std::string& w, long long n, const std::string& where) {
  const std::string what = where + " " + w;
  if (w == "FIELD") {
    check_field(s, where);
  } else if (w == "SCALARS") {
    (void)s.word();
    const std::string type = s.word();
    // An optional component count, then an optional LOOKUP_TABLE line.
    const std::size_t back = s.position();
    long long components = 1;
    if (std::string c = s.word(); !c.empty() && std::isdigit(static_cast<unsigned char>(c[0])))
      components = std::atoll(c.c_str());
    else
      s.seek(back);
    if (components < 1 || components > 4) fail(s.path(), what, "components must be 1 to 4");
    const std::size_t before_table = s.position();
    if (s.word() == "LOOKUP_TABLE")
      (void)s.word();
    else
      s.seek(before_table);
    check_typed_values(s, n * components, type, what);
  } else if (w == "COLOR_SCALARS") {
    (void)s.word();
    const long long k = count_word(s, what);
    if (k < 1 || k > 4) fail(s.path(), what, "components must be 1 to 4");
    check_typed_values(s, n * k, s.peek_binary() ? "unsigned_char" : "float", what);
  } else if (w == "LOOKUP_TABLE") {
    (void)s.word();
    const long long k = count_word(s, what);
    check_typed_values(s, 4 * k, s.peek_binary() ? "unsigned_char" : "float", what);
  } else if (w == "VECTORS" || w == "NORMALS" || w == "TENSORS" || w == "TENSORS6") {
    (void)s.word();
    const long long per = w == "TENSORS" ? 9 : w == "TENSORS6" ? 6 : 3;
    check_typed_values(s, n * per, s.word(), what);
  } else if (w == "TEXTURE_COORDINATES") {
    (void)s.word();
    const long long dim = count_word(s, what);
    if (dim < 1 || dim > 3) fail(s.path(), what, "dimension must be 1 to 3");
    check_typed_values(s, n * dim, s.word(), what);
  } else if (w == "GLOBAL_IDS" || w == "PEDIGREE_IDS") {
    (void)s.word();
    check_typed_values(s, n, s.word(), what);
  } else {
    return false;
  }
  return true;
}

// METADATA (format 4.1 and later): text lines (COMPONENT_NAMES, INFORMATION,
// NAME, DATA, ...) up to a blank line. VTK takes a line that starts with a
// NUL byte for the blank one, so a block running into binary data would put
// VTK and this check out of step: control bytes and a missing end refuse it.
void skip_metadata(Scanner& s) {
  s.end_line();
  while (!s.at_end()) {
    const std::size_t p = s.position();
    s.end_line();
    const std::size_t q = s.position();
    const std::string_view line = s.bytes().substr(p, q - p);
    if (line == "\n") return;  // the blank line that ends the block
    for (const char ch : line.substr(0, line.size() - 1))
      if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\r')
        fail(s.path(), "METADATA", "block holds binary data (it is not closed by a blank line)");
  }
  fail(s.path(), "METADATA", "file is truncated (the block is not closed by a blank line)");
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
  const std::size_t dataset = bytes.find("DATASET POLYDATA");
  if (dataset == std::string::npos)
    fail(path, "header", "legacy VTK file does not hold POLYDATA", "convert it to a surface first");
  Scanner s(bytes, path, binary);
  s.seek(dataset + 16);
  long long points = -1, tuples = -1;
  std::string where = "dataset";
  for (std::string w = s.word(); !w.empty(); w = s.word()) {
    if (w == "POINT_DATA" || w == "CELL_DATA") {
      tuples = count_word(s, w);
      where = w;
    } else if (w == "METADATA") {
      skip_metadata(s);
    } else if (where == "dataset" && w == "FIELD") {
      check_field(s, where);  // dataset-level FIELD data (VTK writes the frame there)
    } else if (where != "dataset") {
      if (!check_attribute(s, w, tuples, where)) fail(path, where, "unsupported block '" + w.substr(0, 40) + "'");
    } else if (w == "POINTS") {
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
    } else {
      fail(path, "dataset", "unsupported block '" + w.substr(0, 40) + "'");
    }
  }
  if (points < 0) fail(path, "POINTS", "no POINTS block");
}

}  // namespace cranio::io
