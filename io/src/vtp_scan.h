// Private: reading the XML part of a .vtp without an XML parser, for the
// checks that run before VTK (vtp_check.cpp, vtp_strings.cpp).
#pragma once

#include <cctype>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cranio::io::vtp {

// The value of name="..." in one tag's text.
inline std::optional<std::string> attribute(const std::string& tag, const std::string& name) {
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
inline std::vector<std::pair<std::size_t, std::string>> tags(const std::string& b, const std::string& start,
                                                             std::size_t end) {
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

inline int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// Turns base64 digits (values 0..63) into bytes, 6 bits in, 8 bits out.
struct Base64Bits {
  unsigned bits = 0;
  int nbits = 0;
  void push(int value, std::string& out) {
    bits = (bits << 6) | static_cast<unsigned>(value);
    nbits += 6;
    if (nbits >= 8) {
      nbits -= 8;
      out.push_back(static_cast<char>((bits >> nbits) & 0xFF));
    }
  }
};

// Decodes base64 from `at` (whitespace skipped) until `want` bytes or the end.
inline std::string base64_prefix(const std::string& b, std::size_t at, std::size_t want) {
  std::string out;
  Base64Bits d;
  for (std::size_t i = at; i < b.size() && out.size() < want; ++i) {
    const int v = base64_value(b[i]);
    if (v < 0) {
      if (b[i] == '=' || b[i] == '<') break;
      continue;
    }
    d.push(v, out);
  }
  return out;
}

// Where an array's values are, by VTK 9.1's own rule: an `offset`
// attribute means the appended section whatever `format` says; otherwise
// `format` "binary" means inline base64, anything else inline text.
enum class Storage { Ascii, Inline, Appended };
inline Storage storage(const std::string& tag) {
  if (attribute(tag, "offset")) return Storage::Appended;
  return attribute(tag, "format").value_or("") == "binary" ? Storage::Inline : Storage::Ascii;
}

struct Layout {
  bool little_endian = true;
  int header_bytes = 4;    // header_type UInt32 or UInt64
  double max_ratio = 1.0;  // uncompressed / stored bytes
  bool compressed = false;
};

inline std::uint64_t word(const std::string& d, std::size_t i, const Layout& l) {
  std::uint64_t v = 0;
  for (int k = 0; k < l.header_bytes; ++k) {
    const auto byte = static_cast<unsigned char>(d[i + static_cast<std::size_t>(k)]);
    v = l.little_endian ? v | (static_cast<std::uint64_t>(byte) << (8 * k)) : (v << 8) | byte;
  }
  return v;
}

}  // namespace cranio::io::vtp
