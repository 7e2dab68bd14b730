// Sorting large arrays over the OpenMP threads: the range is cut into one
// block per thread, the blocks are sorted at once and merged pairwise. The
// result is that of std::sort whenever the order is total (no two elements
// compare equal), as for the mesh stages' edge keys.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <vector>

namespace cranio::surface_detail {

template <class T, class Less = std::less<T>>
void parallel_sort(std::vector<T>& v, Less less = Less{}) {
  constexpr std::size_t kSerialBelow = 1 << 16;  // smaller arrays: threads cost more than they give
  const int threads = omp_in_parallel() ? 1 : omp_get_max_threads();
  const std::size_t blocks = v.size() < kSerialBelow ? 1 : static_cast<std::size_t>(std::max(1, threads));
  if (blocks == 1) {
    std::sort(v.begin(), v.end(), less);
    return;
  }
  std::vector<std::size_t> cut(blocks + 1);
  for (std::size_t b = 0; b <= blocks; ++b) cut[b] = v.size() * b / blocks;
#pragma omp parallel for schedule(static, 1)
  for (long b = 0; b < static_cast<long>(blocks); ++b) {
    const auto u = static_cast<std::size_t>(b);
    std::sort(v.begin() + static_cast<std::ptrdiff_t>(cut[u]), v.begin() + static_cast<std::ptrdiff_t>(cut[u + 1]),
              less);
  }
  // Pairwise merges, each round's merges in parallel.
  for (std::size_t width = 1; width < blocks; width *= 2) {
#pragma omp parallel for schedule(static, 1)
    for (long b = 0; b < static_cast<long>(blocks); b += static_cast<long>(2 * width)) {
      const auto u = static_cast<std::size_t>(b);
      if (u + width >= blocks) continue;
      const auto first = v.begin() + static_cast<std::ptrdiff_t>(cut[u]);
      const auto middle = v.begin() + static_cast<std::ptrdiff_t>(cut[u + width]);
      const auto last = v.begin() + static_cast<std::ptrdiff_t>(cut[std::min(blocks, u + 2 * width)]);
      std::inplace_merge(first, middle, last, less);
    }
  }
}

}  // namespace cranio::surface_detail
