// The data rows of the small CSV tables cranio compiles in (reference
// curves, growth standards): one callback per row after the header line,
// with its line number for messages; '\r' line ends and blank lines pass.
#pragma once

#include <sstream>
#include <string>

namespace cranio::compare_detail {

template <class RowFn>
void for_each_csv_row(const std::string& text, RowFn&& row) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 || line.empty()) continue;  // the header
    row(line, number);
  }
}

}  // namespace cranio::compare_detail
