#include <cranio/core/text_format.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <vector>

namespace cranio {

std::string strf(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string out;
  if (n > 0) {
    std::vector<char> text(static_cast<std::size_t>(n) + 1);
    std::vsnprintf(text.data(), text.size(), format, again);
    out.assign(text.data(), static_cast<std::size_t>(n));
  }
  va_end(again);
  return out;
}

std::string fixed_number(double x, int digits, const std::string& missing) {
  return std::isfinite(x) ? strf("%.*f", digits, x) : missing;
}

}  // namespace cranio
