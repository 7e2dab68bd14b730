// Errors inside parallel regions: an exception thrown by
// any body of a parallel loop is rethrown after the loop, of its own type,
// instead of ending the process (std::terminate).
#include <gtest/gtest.h>

#include <cranio/core/error.h>
#include <cranio/core/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace cranio::test {
namespace {

TEST(ParallelFor, EveryBodyRunsOnce) {
  std::vector<int> runs(1000, 0);
  parallel_for(
      runs.size(), [&](std::size_t i) { ++runs[i]; }, 7);
  EXPECT_EQ(std::count(runs.begin(), runs.end(), 1), 1000);
}

TEST(ParallelFor, TheLowestIndexsErrorIsRethrownAfterTheLoopWithItsType) {
  std::atomic<int> done{0};
  const auto body = [&](std::size_t i) {
    if (i == 700) throw std::runtime_error("body 700");  // not one of cranio's errors
    if (i == 300) throw InputError("body 300", ErrorContext("slice_0300.dcm"));
    ++done;
  };
  try {
    parallel_for(1000, body);
    ADD_FAILURE() << "no error came out of the loop";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), "body 300");  // the one a serial loop would have thrown
    EXPECT_EQ(e.context().file, "slice_0300.dcm");
  }
  EXPECT_EQ(done.load(), 998);  // the other bodies all ran
  try {
    parallel_for(1000, [](std::size_t i) {
      if (i % 250 == 249) throw std::runtime_error("body " + std::to_string(i));
    });
    ADD_FAILURE() << "no error came out of the loop";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "body 249");
  }
}

}  // namespace
}  // namespace cranio::test
