// Numbers into text for reports, messages and summaries, one way everywhere.
#pragma once

#include <string>

namespace cranio {

// printf into a std::string, of any length.
std::string strf(const char* format, ...) __attribute__((format(printf, 1, 2)));

// `x` with `digits` decimals ("%.*f"); `missing` when x is NaN or infinite.
std::string fixed_number(double x, int digits, const std::string& missing = "unknown");

}  // namespace cranio
