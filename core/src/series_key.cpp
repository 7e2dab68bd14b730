#include <cranio/core/hash.h>
#include <cranio/core/privacy.h>

namespace cranio {

std::string series_key(const std::string& series_uid) {
  return sha256_hex(series_uid).substr(0, 16);
}

}  // namespace cranio
