// String arrays of a .vtp, counted before VTK reads them: VTK 9.1 writes
// every string it finds in an array's data into the array, past its end
// when the data holds more strings than the Piece's counts give it room for
// (a heap overflow found by fuzz_landmarks). The array's data, appended
// (raw or base64) or inline (base64), plain or zlib-compressed, is decoded
// and inflated here and its strings ('\0'-terminated) counted; LZ4 and LZMA
// data are left to VTK (docs/reliability.md).
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <utility>

#include "io_common.h"
#include "vtp_check.h"
#include "vtp_scan.h"

namespace cranio::io {
namespace {

constexpr std::uint64_t kMaxStringBytes = 64ull << 20;  // far above any landmark or label array

// Reads an array's stored bytes from `at`: raw, or base64 in units (VTK
// encodes the header and the data each as a unit of their own).
class Stored {
 public:
  Stored(const std::string& b, std::size_t at, bool base64, const std::filesystem::path& path, std::string what)
      : b_(b), at_(at), base64_(base64), path_(path), what_(std::move(what)) {}
  // The next unit of n bytes.
  std::string take(std::uint64_t n) {
    if (n > b_.size()) fail(path_, what_, "file is truncated (string array)");
    if (!base64_) {
      if (at_ + n > b_.size()) fail(path_, what_, "file is truncated (string array)");
      at_ += n;
      return b_.substr(at_ - n, n);
    }
    std::string out;
    vtp::Base64Bits d;
    std::uint64_t chars = 4 * ((n + 2) / 3);
    while (chars > 0) {
      if (at_ >= b_.size()) fail(path_, what_, "file is truncated (string array)");
      const char c = b_[at_++];
      if (std::isspace(static_cast<unsigned char>(c))) continue;
      --chars;
      const int v = vtp::base64_value(c);
      if (v >= 0) d.push(v, out);  // v < 0: '=' padding
    }
    out.resize(std::min<std::uint64_t>(out.size(), n));
    if (out.size() < n) fail(path_, what_, "file is truncated (string array)");
    return out;
  }

 private:
  const std::string& b_;
  std::size_t at_;
  bool base64_;
  const std::filesystem::path& path_;
  std::string what_;
};

// The array's data at `at` (its header first), decoded and inflated.
std::string array_bytes(const std::string& b, std::size_t at, bool base64, const vtp::Layout& l,
                        const std::filesystem::path& path, const std::string& what) {
  const auto h = static_cast<std::size_t>(l.header_bytes);
  Stored in(b, at, base64, path, what);
  if (!l.compressed) {
    const std::uint64_t n = vtp::word(in.take(h), 0, l);
    if (n > kMaxStringBytes) fail(path, what, "string array is implausibly large");
    return in.take(n);
  }
  // The header unit: block count, block size, last block size, then the
  // compressed size of each block; read as one unit in base64.
  const std::string first = base64 ? std::string() : in.take(3 * h);
  const std::uint64_t blocks = vtp::word(base64 ? vtp::base64_prefix(b, at, 3 * h) : first, 0, l);
  if (blocks > b.size() / h) fail(path, what, "string array is implausibly large");
  const std::string head = base64 ? in.take((3 + blocks) * h) : first + in.take(blocks * h);
  const std::uint64_t block = vtp::word(head, h, l), last = vtp::word(head, 2 * h, l);
  if ((blocks > 0 && block > kMaxStringBytes / blocks) || last > block)
    fail(path, what, "string array is implausibly large");
  std::uint64_t total = 0;
  for (std::uint64_t i = 0; i < blocks; ++i) {
    const std::uint64_t stored = vtp::word(head, (3 + i) * h, l);
    if (stored > b.size() - total) fail(path, what, "file is truncated (string array)");
    total += stored;
  }
  const std::string stored_all = in.take(total);
  std::string out;
  std::size_t data = 0;
  for (std::uint64_t i = 0; i < blocks; ++i) {
    const std::uint64_t stored = vtp::word(head, (3 + i) * h, l);
    uLongf size = static_cast<uLongf>(i + 1 == blocks && last != 0 ? last : block);
    std::string chunk(size, '\0');
    if (uncompress(reinterpret_cast<Bytef*>(chunk.data()), &size,
                   reinterpret_cast<const Bytef*>(stored_all.data() + data), static_cast<uLong>(stored)) != Z_OK)
      fail(path, what, "compressed string array cannot be inflated");
    out.append(chunk, 0, size);
    data += stored;
  }
  return out;
}

// Values the array has room for: its section's count times its components.
double room(const std::string& b, std::size_t tag_at, const std::string& tag) {
  auto last = [&](const char* s) {
    const std::size_t p = b.rfind(s, tag_at);
    return p == std::string::npos ? 0.0 : static_cast<double>(p) + 1.0;
  };
  const std::size_t piece_at = b.rfind("<Piece", tag_at);
  const std::string piece = piece_at == std::string::npos ? "" : b.substr(piece_at, b.find('>', piece_at) - piece_at);
  auto count = [&](const std::string& t, const char* n) {
    return std::strtod(vtp::attribute(t, n).value_or("0").c_str(), nullptr);
  };
  const double components = std::max(1.0, count(tag, "NumberOfComponents"));
  if (last("<PointData") > last("</PointData>")) return count(piece, "NumberOfPoints") * components;
  if (last("<CellData") > last("</CellData>"))
    return (count(piece, "NumberOfVerts") + count(piece, "NumberOfLines") + count(piece, "NumberOfStrips") +
            count(piece, "NumberOfPolys")) *
           components;
  return count(tag, "NumberOfTuples") * components;
}

}  // namespace

void check_vtp_strings(const std::string& b, std::size_t xml_end, std::optional<std::size_t> appended, bool base64,
                       const vtp::Layout& l, const std::filesystem::path& path) {
  if (l.compressed && l.max_ratio != 1032.0) return;  // plain or zlib only
  for (const auto& [tag_end, tag] : vtp::tags(b, "<Array", xml_end)) {
    const vtp::Storage where = vtp::storage(tag);
    if (vtp::attribute(tag, "type").value_or("") != "String" || where == vtp::Storage::Ascii) continue;
    const std::string what = "string array " + vtp::attribute(tag, "Name").value_or("?");
    if (where == vtp::Storage::Appended && !appended) continue;  // check_vtp_sizes refuses it
    const std::size_t at = where == vtp::Storage::Inline
                               ? tag_end
                               : *appended + static_cast<std::size_t>(std::strtod(
                                                 vtp::attribute(tag, "offset").value_or("0").c_str(), nullptr));
    const std::string data = array_bytes(b, at, where == vtp::Storage::Inline || base64, l, path, what);
    const auto strings = static_cast<double>(std::count(data.begin(), data.end(), '\0'));
    const double values = room(b, tag_end - tag.size() - 1, tag);
    if (strings > values)
      fail(path, what,
           "holds " + std::to_string(static_cast<long long>(strings)) + " strings for " +
               std::to_string(static_cast<long long>(values)) + " values");
  }
}

}  // namespace cranio::io
