// The fuzz targets (fuzz/) run once on every seed that fuzz/make_seeds makes
// from the test data: they keep compiling in the normal build, and every
// seed reads without a crash (docs/reliability.md). The fuzzing itself is
// fuzz/run, on the asan preset's build.
#include <gtest/gtest.h>

#include <cstdlib>

#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

TEST(FuzzTargets, ReplayTheirSeeds) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data missing: the seeds are made from it";
  ScratchDir dir;
  const fs::path seeds = dir / "seeds";
  const std::string make = "'" + std::string(CRANIO_SOURCE_DIR) + "/fuzz/make_seeds' '" + CRANIO_BINARY + "' '" +
                           seeds.string() + "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(make.c_str()), 0) << make;
  for (const auto& [target, kind] : std::vector<std::pair<std::string, std::string>>{{"fuzz_mesh_readers", "mesh"},
                                                                                     {"fuzz_landmarks", "landmarks"},
                                                                                     {"fuzz_config", "config"},
                                                                                     {"fuzz_dicom_series", "dicom"}}) {
    std::string files;
    int n = 0;
    for (const auto& e : fs::directory_iterator(seeds / kind)) {
      files += " '" + e.path().string() + "'";
      ++n;
    }
    EXPECT_GE(n, 3) << kind;
    const std::string run = "'" + std::string(CRANIO_FUZZ_DIR) + "/" + target + "'" + files + " > '" +
                            (dir / (target + ".log")).string() + "' 2>&1";
    EXPECT_EQ(std::system(run.c_str()), 0) << target << ": " << read_file(dir / (target + ".log"));
  }
}

}  // namespace
}  // namespace cranio::test
