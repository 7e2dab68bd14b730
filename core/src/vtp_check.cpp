// Size check of .vtp files: every count VTK allocates by must be possible
// for the file's size. Uncompressed data holds at least one byte per value;
// compressed data at most the compressor's largest ratio (zlib 1032:1, LZ4
// 255:1; LZMA is bounded at 10000:1 here). Checked: the Piece's counts;
// each binary array's header (its byte count, or the number of compressed
// blocks and their sizes), for appended raw and base64 data and inline
// base64 data. The XML itself is left to VTK, which reports its errors.
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <utility>
#include <vector>

#include "io_common.h"
#include "vtp_check.h"

namespace cranio::io {
namespace {

// The value of name="..." in one tag's text.
std::optional<std::string> attribute(const std::string& tag, const std::string& name) {
  for (std::size_t at = tag.find(name); at != std::string::npos; at = tag.find(name, at + 1)) {
    if (at == 0 || !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
    std::size_t i = at + name.size();
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (i >= tag.size() || tag[i] != '=') continue;
    const std::size_t open = tag.find('"', i);
    const std::size_t close = open == std::string::npos ? open : tag.find('"', open + 1);
    if (close == std::string::npos) return std::nullopt;
    return tag.substr(open + 1, close - open - 1);
  }
  return std::nullopt;
}

// Every tag starting with `start` ("<Piece", "<DataArray") in b[0, end).
std::vector<std::pair<std::size_t, std::string>> tags(const std::string& b, const std::string& start, std::size_t end) {
  std::vector<std::pair<std::size_t, std::string>> out;
  for (std::size_t at = b.find(start); at != std::string::npos && at < end; at = b.find(start, at + 1)) {
    const std::size_t close = b.find('>', at);
    if (close == std::string::npos || close >= end) break;
    const char next = b[at + start.size()];
    if (std::isspace(static_cast<unsigned char>(next)) || next == '>' || next == '/')
      out.emplace_back(close + 1, b.substr(at, close - at));
  }
  return out;
}

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// Decodes base64 from `at` (whitespace skipped) until `want` bytes or the end.
std::string base64_prefix(const std::string& b, std::size_t at, std::size_t want) {
  std::string out;
  unsigned bits = 0;
  int nbits = 0;
  for (std::size_t i = at; i < b.size() && out.size() < want; ++i) {
    const int v = base64_value(b[i]);
    if (v < 0) {
      if (b[i] == '=' || b[i] == '<') break;
      continue;
    }
    bits = (bits << 6) | static_cast<unsigned>(v);
    nbits += 6;
    if (nbits >= 8) {
      nbits -= 8;
      out.push_back(static_cast<char>((bits >> nbits) & 0xFF));
    }
  }
  return out;
}

struct Layout {
  bool little_endian = true;
  int header_bytes = 4;    // header_type UInt32 or UInt64
  double max_ratio = 1.0;  // uncompressed / stored bytes
  bool compressed = false;
};

std::uint64_t word(const std::string& d, std::size_t i, const Layout& l) {
  std::uint64_t v = 0;
  for (int k = 0; k < l.header_bytes; ++k) {
    const auto byte = static_cast<unsigned char>(d[i + static_cast<std::size_t>(k)]);
    v = l.little_endian ? v | (static_cast<std::uint64_t>(byte) << (8 * k)) : (v << 8) | byte;
  }
  return v;
}

// An array's header, decoded: the bytes after it must hold what it declares.
void check_header(const std::string& head, std::size_t available, const Layout& l, const std::filesystem::path& path,
                  const std::string& what) {
  const auto h = static_cast<std::size_t>(l.header_bytes);
  if (head.size() < (l.compressed ? 3 : 1) * h) fail(path, what, "file is truncated (array header)");
  if (!l.compressed) {
    if (word(head, 0, l) > available) fail(path, what, "array declares more bytes than the file holds");
    return;
  }
  const std::uint64_t blocks = word(head, 0, l), block = word(head, h, l), last = word(head, 2 * h, l);
  if (blocks > available / h) fail(path, what, "array declares more compressed blocks than the file holds");
  const double uncompressed = static_cast<double>(block) * static_cast<double>(blocks) + static_cast<double>(last);
  if (uncompressed > l.max_ratio * static_cast<double>(available) + 4096.0)
    fail(path, what, "array declares more data than its compressed bytes can hold");
}

}  // namespace

void check_vtp_sizes(const std::string& b, const std::filesystem::path& path) {
  const std::size_t root_end = b.find('>', b.find("<VTKFile"));
  if (root_end == std::string::npos) fail(path, "header", "not a VTK XML file");
  const std::string root = b.substr(b.find("<VTKFile"), root_end - b.find("<VTKFile"));
  Layout l;
  l.little_endian = attribute(root, "byte_order").value_or("LittleEndian") != "BigEndian";
  l.header_bytes = attribute(root, "header_type").value_or("UInt32") == "UInt64" ? 8 : 4;
  if (const auto c = attribute(root, "compressor")) {
    l.compressed = !c->empty();
    l.max_ratio = c->find("LZ4") != std::string::npos ? 255.0 : c->find("LZMA") != std::string::npos ? 10000.0 : 1032.0;
  }
  const double file = static_cast<double>(b.size());
  const double limit = l.compressed ? l.max_ratio * file : file;
  // The XML ends where the appended data begins (raw bytes follow).
  const std::size_t a = b.find("<AppendedData");
  const std::size_t xml_end = a == std::string::npos ? b.size() : a;
  for (const auto& [end, tag] : tags(b, "<Piece", xml_end))
    for (const char* n : {"NumberOfPoints", "NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys"})
      if (const auto v = attribute(tag, n); v && !(std::strtod(v->c_str(), nullptr) <= limit))
        fail(path, n, "declares " + *v + " items, more than a file of this size can hold");
  // Appended data starts after the '_' that follows <AppendedData ...>.
  std::optional<std::size_t> appended;
  bool appended_base64 = false;
  if (a != std::string::npos) {
    const std::size_t end = b.find('>', a);
    const std::size_t underscore = end == std::string::npos ? end : b.find('_', end);
    if (underscore == std::string::npos) fail(path, "AppendedData", "file is truncated (no data)");
    appended_base64 = attribute(b.substr(a, end - a), "encoding").value_or("raw") == "base64";
    appended = underscore + 1;
  }
  const auto h = static_cast<std::size_t>(l.header_bytes);
  const std::size_t head_bytes = 3 * h;
  auto arrays = tags(b, "<DataArray", xml_end);
  for (auto& t : tags(b, "<Array", xml_end)) arrays.push_back(std::move(t));
  for (const auto& [tag_end, tag] : arrays) {
    const std::string what = "DataArray " + attribute(tag, "Name").value_or("?");
    // VTK's writers always name it; VTK's reader leaks on the arrays it then
    // fails to parse (VTK 9.1).
    const std::optional<std::string> named = attribute(tag, "format");
    if (!named) fail(path, what, "no format attribute (ascii, binary or appended)");
    const std::string& format = *named;
    if (format == "binary") {
      const std::size_t close = b.find('<', tag_end);
      const std::size_t stored = (close == std::string::npos ? b.size() : close) - tag_end;
      check_header(base64_prefix(b, tag_end, head_bytes), stored * 3 / 4, l, path, what);
    } else if (format == "appended") {
      if (!appended) fail(path, what, "appended array without AppendedData");
      const double offset = std::strtod(attribute(tag, "offset").value_or("0").c_str(), nullptr);
      if (!(offset >= 0.0) || offset >= static_cast<double>(b.size() - *appended))
        fail(path, what, "offset beyond the appended data");
      const std::size_t at = *appended + static_cast<std::size_t>(offset);
      if (appended_base64) {
        check_header(base64_prefix(b, at, head_bytes), (b.size() - at) * 3 / 4, l, path, what);
      } else {
        const std::string head = b.substr(at, head_bytes);
        check_header(head, b.size() - at - std::min(head.size(), h), l, path, what);
      }
    }
  }
}

}  // namespace cranio::io
