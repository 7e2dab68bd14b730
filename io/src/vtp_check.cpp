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
#include <functional>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "io_common.h"
#include "vtp_check.h"
#include "vtp_scan.h"

namespace cranio::io {
namespace {

using vtp::attribute;
using vtp::base64_prefix;
using vtp::Layout;
using vtp::tags;
using vtp::word;

// An array's header, decoded (`head(n)`: its first n bytes, or fewer at the
// end of the file): the bytes after it must hold what it declares, the
// compressed size of every block included (VTK allocates each block by it).
void check_header(const std::function<std::string(std::size_t)>& head, std::size_t available, const Layout& l,
                  const std::filesystem::path& path, const std::string& what) {
  const auto h = static_cast<std::size_t>(l.header_bytes);
  const std::string first = head((l.compressed ? 3 : 1) * h);
  if (first.size() < (l.compressed ? 3 : 1) * h) fail(path, what, "file is truncated (array header)");
  if (!l.compressed) {
    if (word(first, 0, l) > available) fail(path, what, "array declares more bytes than the file holds");
    return;
  }
  const std::uint64_t blocks = word(first, 0, l), block = word(first, h, l), last = word(first, 2 * h, l);
  if (blocks > available / h) fail(path, what, "array declares more compressed blocks than the file holds");
  const double uncompressed = static_cast<double>(block) * static_cast<double>(blocks) + static_cast<double>(last);
  if (uncompressed > l.max_ratio * static_cast<double>(available) + 4096.0)
    fail(path, what, "array declares more data than its compressed bytes can hold");
  const std::string all = head((3 + blocks) * h);
  if (all.size() < (3 + blocks) * h) fail(path, what, "file is truncated (array header)");
  double compressed = 0.0;
  for (std::uint64_t k = 0; k < blocks; ++k) compressed += static_cast<double>(word(all, (3 + k) * h, l));
  if (compressed > static_cast<double>(available))
    fail(path, what, "array's compressed blocks are larger than the file holds");
}

// Inside FieldData, PointData and CellData VTK makes an array of every
// element, and dereferences a null one for an element it cannot make
// (VTK 9.1, found by fuzz_mesh_readers): only arrays, and the information
// keys VTK nests in them, may appear there.
void check_data_sections(const std::string& b, std::size_t xml_end, const std::filesystem::path& path) {
  static const std::set<std::string> kAllowed{"DataArray", "Array", "InformationKey", "Value"};
  for (const std::string section : {"FieldData", "PointData", "CellData"}) {
    for (std::size_t at = b.find("<" + section); at < xml_end; at = b.find("<" + section, at + 1)) {
      const std::size_t open_end = b.find('>', at);
      if (open_end == std::string::npos || b[open_end - 1] == '/') continue;  // <PointData/>
      const std::size_t close = std::min(b.find("</" + section, open_end), xml_end);
      for (std::size_t t = b.find('<', open_end); t < close; t = b.find('<', t + 1)) {
        std::size_t e = t + 1;
        while (e < close && std::isalnum(static_cast<unsigned char>(b[e]))) ++e;
        const std::string name = b.substr(t + 1, e - t - 1);
        if (!name.empty() && !kAllowed.count(name))
          fail(path, section, "element <" + name.substr(0, 40) + "> is not a data array");
      }
    }
  }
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
    // VTK dereferences a null array for a type it does not know (VTK 9.1).
    static const std::set<std::string> kTypes{"Int8",  "UInt8",  "Int16",   "UInt16",  "Int32",  "UInt32",
                                              "Int64", "UInt64", "Float32", "Float64", "String", "Bit"};
    if (!kTypes.count(attribute(tag, "type").value_or("")))
      fail(path, what, "unknown type '" + attribute(tag, "type").value_or("").substr(0, 40) + "'");
    if (*named != "ascii" && *named != "binary" && *named != "appended")
      fail(path, what, "unknown format '" + named->substr(0, 40) + "' (ascii, binary or appended)");
    const vtp::Storage where = vtp::storage(tag);
    if (where == vtp::Storage::Inline) {
      const std::size_t close = b.find('<', tag_end);
      const std::size_t stored = (close == std::string::npos ? b.size() : close) - tag_end;
      const std::size_t start = tag_end;  // a structured binding cannot be captured (clang 14)
      check_header([&](std::size_t n) { return base64_prefix(b, start, n); }, stored * 3 / 4, l, path, what);
    } else if (where == vtp::Storage::Appended) {
      if (!appended) fail(path, what, "appended array without AppendedData");
      const double offset = std::strtod(attribute(tag, "offset").value_or("0").c_str(), nullptr);
      if (!(offset >= 0.0) || offset >= static_cast<double>(b.size() - *appended))
        fail(path, what, "offset beyond the appended data");
      const std::size_t at = *appended + static_cast<std::size_t>(offset);
      if (appended_base64) {
        check_header([&](std::size_t n) { return base64_prefix(b, at, n); }, (b.size() - at) * 3 / 4, l, path, what);
      } else {
        const std::size_t header = std::min(b.size() - at, head_bytes);
        check_header([&](std::size_t n) { return b.substr(at, n); }, b.size() - at - std::min(header, h), l, path,
                     what);
      }
    }
  }
  check_data_sections(b, xml_end, path);
  check_vtp_strings(b, xml_end, appended, appended_base64, l, path);
}

}  // namespace cranio::io
