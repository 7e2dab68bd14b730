// The mesh stages' parallel sort (surface/src/parallel_sort.h) against
// std::sort, on arrays large enough to be cut into blocks.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "parallel_sort.h"

namespace {

TEST(ParallelSort, EqualsStdSortOnATotalOrderForAnyThreadCount) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<long long> key(0, 5000);  // many equal keys, told apart by the index
  std::vector<std::pair<long long, int>> v(300001);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {key(rng), static_cast<int>(i)};
  std::vector<std::pair<long long, int>> expected = v;
  std::sort(expected.begin(), expected.end());
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3, 5}) {
    omp_set_num_threads(threads);
    std::vector<std::pair<long long, int>> got = v;
    cranio::surface_detail::parallel_sort(got);
    EXPECT_EQ(got, expected) << threads << " threads";
  }
  omp_set_num_threads(saved);
}

TEST(ParallelSort, WithEqualElementsTheResultIsSortedAndAPermutation) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> key(0, 99);
  std::vector<int> v(200000);
  for (int& x : v) x = key(rng);
  std::vector<int> order(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  cranio::surface_detail::parallel_sort(order, [&](int a, int b) { return v[a] < v[b]; });
  EXPECT_TRUE(std::is_sorted(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; }));
  std::vector<int> seen = order;
  std::sort(seen.begin(), seen.end());
  for (std::size_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], static_cast<int>(i));
}

}  // namespace
