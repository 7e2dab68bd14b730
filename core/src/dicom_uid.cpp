// UIDs for the results objects: under a configured root, or 2.25 followed
// by the decimal value of a random 128-bit UUID (ITU-T X.667 / PS3.5 B.2).
#include <cranio/core/dicom_uid.h>
#include <cranio/core/error.h>

#include <algorithm>
#include <array>
#include <random>

namespace cranio {
namespace {

// 128 random bits, version 4 UUID layout.
std::array<std::uint32_t, 4> random_uuid() {
  std::random_device rd;
  std::array<std::uint32_t, 4> u{rd(), rd(), rd(), rd()};
  u[1] = (u[1] & 0xFFFF0FFFU) | 0x00004000U;  // version 4
  u[2] = (u[2] & 0x3FFFFFFFU) | 0x80000000U;  // variant 10
  return u;
}

// The 128-bit number (big-endian words) in decimal.
std::string decimal(std::array<std::uint32_t, 4> words) {
  std::string digits;
  auto zero = [&] { return std::all_of(words.begin(), words.end(), [](std::uint32_t w) { return w == 0; }); };
  while (!zero()) {
    std::uint64_t rem = 0;
    for (auto& w : words) {
      const std::uint64_t cur = (rem << 32) | w;
      w = static_cast<std::uint32_t>(cur / 10);
      rem = cur % 10;
    }
    digits.push_back(static_cast<char>('0' + rem));
  }
  if (digits.empty()) digits = "0";
  std::reverse(digits.begin(), digits.end());
  return digits;
}

bool valid_root(const std::string& root) {
  if (root.empty() || root.size() > 40 || root.front() == '.' || root.back() == '.') return false;
  for (std::size_t i = 0; i < root.size(); ++i) {
    const char c = root[i];
    if (c == '.') {
      if (root[i - 1] == '.') return false;
    } else if (c < '0' || c > '9') {
      return false;
    } else if (c == '0' && (i == 0 || root[i - 1] == '.') && i + 1 < root.size() && root[i + 1] != '.') {
      return false;  // a component with a leading zero
    }
  }
  return true;
}

}  // namespace

std::string new_dicom_uid(const std::string& root) {
  if (root.empty()) return "2.25." + decimal(random_uuid());
  if (!valid_root(root))
    throw InputError("not a DICOM UID root: \"" + root + "\"", ErrorContext("", "", "[dicom.output] uid_root"),
                     "give digits and dots without leading zeros, at most 40 characters, or leave it empty for 2.25");
  // The root's own digits, then a random part that keeps the UID within 64.
  std::string tail = decimal(random_uuid());
  tail = tail.substr(0, std::min<std::size_t>(tail.size(), 64 - root.size() - 1));
  while (tail.size() > 1 && tail.front() == '0') tail.erase(tail.begin());
  return root + "." + tail;
}

}  // namespace cranio
