// Hashes: SHA-256 for content keys, HMAC-SHA256 for pseudonyms, and Splitmix64 (Steele,
// Lea & Flood 2014), a fast 64-bit mixing function for deterministic,
// seed-derived values (phantom noise, DICOM UIDs) that do not depend on the
// order or thread count in which they are drawn.
#pragma once

#include <cstdint>
#include <string>

namespace cranio {

// SHA-256 of bytes: the 32-byte digest, and as lowercase hex.
std::string sha256_bytes(const std::string& bytes);
std::string sha256_hex(const std::string& bytes);
// Lowercase hex of bytes.
std::string hex_of(const std::string& bytes);
// HMAC-SHA256 (RFC 2104) of message under key, lowercase hex.
std::string hmac_sha256_hex(const std::string& key, const std::string& message);

constexpr std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace cranio
