// Landmark names as people write them.
#include <cranio/core/landmarks.h>

#include <cctype>

namespace cranio {

std::string normalised_landmark_name(const std::string& name) {
  std::string out;
  for (unsigned char c : name)
    if (std::isalnum(c)) out += static_cast<char>(std::toupper(c));
  return out;
}

}  // namespace cranio
