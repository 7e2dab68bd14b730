// Object File Format (OFF, COFF, NOFF): header, counts, vertices, polygons.
// Parsed line by line so that optional per-face colours are skipped safely.
#include <cranio/io/mesh_io.h>

#include "io_common.h"

namespace cranio::io {
namespace fs = std::filesystem;

Mesh read_off(const fs::path& path) {
  return parse_off(read_bytes(path), path);
}

Mesh parse_off(const std::string& bytes, const fs::path& path) {
  std::vector<std::string_view> lines;  // non-empty lines without comments
  {
    LineReader reader(bytes);
    std::string_view line;
    while (reader.next(line)) {
      line = line.substr(0, line.find('#'));
      if (line.find_first_not_of(" \t\r") != std::string_view::npos) lines.push_back(line);
    }
  }
  std::size_t li = 0;
  std::vector<std::string_view> head;  // tokens of the header (keyword + 3 counts)
  while (li < lines.size() && head.size() < 4) {
    Tokens t(lines[li++]);
    std::string_view tok;
    while (t.next(tok)) head.push_back(tok);
  }
  if (head.empty() || head[0].size() < 3 || head[0].substr(head[0].size() - 3) != "OFF")
    fail(path, "header", "not an OFF file (missing 'OFF' keyword)");
  long long counts[3] = {0, 0, 0};
  if (head.size() < 4) fail(path, "header", "file is truncated (missing vertex/face counts)");
  for (int c = 0; c < 3; ++c)
    if (!parse_long(head[static_cast<std::size_t>(c) + 1], counts[c]) || counts[c] < 0)
      fail(path, "header", "malformed vertex/face counts");
  if (static_cast<std::size_t>(counts[0] + counts[1]) > lines.size() - li)
    fail(path, "header",
         "file is truncated (header announces " + std::to_string(counts[0]) + " vertices and " +
             std::to_string(counts[1]) + " faces)");
  std::vector<double> xyz(3 * static_cast<std::size_t>(counts[0]));
  for (long long v = 0; v < counts[0]; ++v) {
    Tokens t(lines[li++]);
    std::string_view tok;
    for (int c = 0; c < 3; ++c) {
      double val = 0;
      if (!t.next(tok)) fail(path, "vertex " + std::to_string(v), "vertex has fewer than 3 coordinates");
      if (!parse_double(tok, val)) fail(path, "vertex " + std::to_string(v), "cannot parse '" + std::string(tok) + "'");
      xyz[3 * static_cast<std::size_t>(v) + static_cast<std::size_t>(c)] = val;
    }
  }
  std::vector<int> faces, poly;
  for (long long f = 0; f < counts[1]; ++f) {
    const auto where = [&] { return "face " + std::to_string(f); };
    Tokens t(lines[li++]);
    std::string_view tok;
    long long n = 0;
    if (!t.next(tok) || !parse_long(tok, n) || n < 3) fail(path, where(), "malformed polygon size");
    poly.clear();
    for (long long k = 0; k < n; ++k) {
      long long idx = 0;
      if (!t.next(tok)) fail(path, where(), "polygon lists fewer indices than its size");
      if (!parse_long(tok, idx) || idx < 0 || idx > 2147483647LL)
        fail(path, where(), "bad vertex index '" + std::string(tok) + "'");
      poly.push_back(static_cast<int>(idx));
    }
    add_polygon(poly, faces);  // trailing colour values on the line are ignored
  }
  Mesh mesh;
  mesh.V = to_vertices(xyz);
  mesh.F = to_faces(faces);
  return mesh;
}

}  // namespace cranio::io

namespace cranio {
Mesh read_off_text(const std::string& text, const std::string& name) {
  return io::parse_off(text, name);
}
}  // namespace cranio
