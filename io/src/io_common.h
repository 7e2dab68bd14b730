// Private helpers shared by the mesh readers and writers.
#pragma once

#include <cranio/core/error.h>
#include <cranio/core/mesh.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cranio::io {

// Whole file in memory: every reader then parses from a buffer, which is
// both the fastest path and makes truncation checks exact.
std::string read_bytes(const std::filesystem::path& path);

[[noreturn]] inline void fail(const std::filesystem::path& path, const std::string& field, const std::string& problem,
                              const std::string& hint = {}) {
  throw InputError(problem, {path.string(), {}, field}, hint);
}

// Fan-triangulates polygon `poly` (vertex indices) into `faces`.
inline void add_polygon(const std::vector<int>& poly, std::vector<int>& faces) {
  for (std::size_t k = 2; k < poly.size(); ++k) {
    faces.push_back(poly[0]);
    faces.push_back(poly[k - 1]);
    faces.push_back(poly[k]);
  }
}

MatrixX3i to_faces(const std::vector<int>& flat);
MatrixX3d to_vertices(const std::vector<double>& flat);

// Splits text into lines without copying; strips a trailing '\r'.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = stop + 1;
    ++number_;
    return true;
  }
  [[nodiscard]] std::size_t line_number() const { return number_; }
  [[nodiscard]] std::size_t position() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

// Whitespace-separated tokens of one line or of a whole buffer.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  bool next(std::string_view& token) {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    token = text_.substr(start, pos_ - start);
    return true;
  }
  [[nodiscard]] std::string_view rest() const { return text_.substr(std::min(pos_, text_.size())); }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
  std::string_view text_;
  std::size_t pos_ = 0;
};

inline bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec == std::errc() && p == s.data() + s.size()) return true;
  // from_chars rejects "nan"/"inf" spellings some writers use; accept them so
  // that validation can name the bad vertex instead of a parse error.
  if (s == "nan" || s == "NaN" || s == "-nan" || s == "NAN") {
    out = std::nan("");
    return true;
  }
  if (s == "inf" || s == "Inf" || s == "INF" || s == "-inf" || s == "-Inf") {
    out = s.front() == '-' ? -HUGE_VAL : HUGE_VAL;
    return true;
  }
  return false;
}

inline bool parse_long(std::string_view s, long long& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

// Appends a double in shortest round-trip form.
inline void append_double(std::string& out, double v) {
  char buf[32];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, p);
}
inline void append_int(std::string& out, long long v) {
  char buf[24];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, p);
}

// Writes bytes to path; throws InputError on failure.
void write_bytes(const std::filesystem::path& path, std::string_view bytes, const std::filesystem::path& target);

// Format-specific entry points (one file each).
Mesh read_ply(const std::filesystem::path& path);
void write_ply(const Mesh& mesh, const std::filesystem::path& tmp, bool ascii, const std::filesystem::path& target);
Mesh read_obj(const std::filesystem::path& path);
void write_obj(const Mesh& mesh, const std::filesystem::path& tmp, const std::filesystem::path& target);
Mesh read_stl(const std::filesystem::path& path);
void write_stl(const Mesh& mesh, const std::filesystem::path& tmp, bool ascii, const std::filesystem::path& target);
Mesh read_off(const std::filesystem::path& path);
// `path` names the source in errors.
Mesh parse_off(const std::string& bytes, const std::filesystem::path& path);
Mesh read_vtk(const std::filesystem::path& path);  // .vtp and legacy .vtk
// Points of a .vtp/.vtk file and their labels (a string array of the point
// data; empty when it has none).
MatrixX3d read_vtk_labelled_points(const std::filesystem::path& path, std::vector<std::string>& labels);
// float_arrays: per-vertex arrays as 32-bit floats (MeshWriteOptions).
void write_vtk(const Mesh& mesh, const std::filesystem::path& tmp, const std::filesystem::path& target,
               bool float_arrays = false);

}  // namespace cranio::io
