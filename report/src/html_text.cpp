#include "html_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cranio::report_detail {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(const std::uint8_t* bytes, std::size_t size) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve(4 * ((size + 2) / 3));
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) | (i + 1 < size ? std::uint32_t{bytes[i + 1]} << 8 : 0u) |
                            (i + 2 < size ? std::uint32_t{bytes[i + 2]} : 0u);
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < size ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < size ? kDigits[n & 63] : '=';
  }
  return out;
}

std::string base64_decode(const std::string& text) {
  std::string out;
  out.reserve(3 * text.size() / 4);
  std::uint32_t n = 0;
  int bits = 0;
  for (const char c : text) {
    int d = -1;
    if (c >= 'A' && c <= 'Z') d = c - 'A';
    if (c >= 'a' && c <= 'z') d = c - 'a' + 26;
    if (c >= '0' && c <= '9') d = c - '0' + 52;
    if (c == '+') d = 62;
    if (c == '/') d = 63;
    if (d < 0) continue;  // padding, line breaks
    n = (n << 6) | static_cast<std::uint32_t>(d);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((n >> bits) & 0xff);
    }
  }
  return out;
}

std::string svg_number(double x, int digits) {
  if (!std::isfinite(x)) return "0";
  char text[48];
  std::snprintf(text, sizeof text, "%.*g", digits, std::abs(x) < 1e-12 ? 0.0 : x);
  return text;
}

std::string css_rgb(const Eigen::Vector3d& rgb) {
  auto byte = [](double v) { return std::to_string(static_cast<int>(std::lround(255.0 * std::clamp(v, 0.0, 1.0)))); };
  return "rgb(" + byte(rgb.x()) + "," + byte(rgb.y()) + "," + byte(rgb.z()) + ")";
}

}  // namespace cranio::report_detail
