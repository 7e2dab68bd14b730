// Failures of the machine, not of the input, exit 6 with the cause and the
// fix (docs/conventions.md): a full disk, a read-only file system. Each runs
// on a small tmpfs the test mounts (as root; skipped, visibly, where mounting
// is not permitted). A wrong path stays bad input, exit 3.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cranio/io.h>
#include <cranio/synth.h>
#include <cerrno>
#include <cstring>

#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

// A tmpfs of `size` at `dir`, unmounted at the end of the test.
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, const std::string& size, bool read_only) : dir_(dir) {
    fs::create_directories(dir);
    const unsigned long flags = read_only ? MS_RDONLY : 0;
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", flags, ("size=" + size).c_str()) == 0;
    if (!mounted_) why_ = std::strerror(errno);
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  Tmpfs(const Tmpfs&) = delete;
  Tmpfs& operator=(const Tmpfs&) = delete;
  [[nodiscard]] bool mounted() const { return mounted_; }
  [[nodiscard]] const std::string& why() const { return why_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string why_;
};

// Temporary files of atomic writes left behind: none may be.
int leftover_temporaries(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) ++n;
  return n;
}

std::string two_heads(const ScratchDir& dir) {
  HeadOptions o;
  o.vertices = 3000;
  write_mesh(infant_head(o).mesh, dir / "a.ply");
  o.flatten_region = "left_anterior";
  o.flatten_depth_mm = 4.0;
  write_mesh(infant_head(o).mesh, dir / "b.ply");
  return (dir / "a.ply").string() + " " + (dir / "b.ply").string();
}

TEST(EnvironmentErrors, AFullDiskIsExit6NamingTheCauseAndLeavesNoPartialFile) {
  ScratchDir dir;
  const std::string inputs = two_heads(dir);
  const Tmpfs full(dir / "small", "256k", false);
  if (!full.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << full.why() << "): run the suite as root";
  const RunResult r = run_cranio("compare " + inputs + " -o " + (dir / "small/out").string());
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("free disk space"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  EXPECT_EQ(leftover_temporaries(dir / "small"), 0);
}

TEST(EnvironmentErrors, AReadOnlyFileSystemIsExit6ForFilesFoldersAndStores) {
  ScratchDir dir;
  const std::string inputs = two_heads(dir);
  const Tmpfs ro(dir / "ro", "1m", true);
  if (!ro.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << ro.why() << "): run the suite as root";
  const RunResult folder = run_cranio("compare " + inputs + " -o " + (dir / "ro/out").string());
  EXPECT_EQ(folder.exit_code, 6) << folder.err;
  EXPECT_NE(folder.err.find("cannot create the output folder: Read-only file system"), std::string::npos) << folder.err;
  const RunResult file = run_cranio("mesh convert " + (dir / "a.ply").string() + " " + (dir / "ro/a.vtp").string());
  EXPECT_EQ(file.exit_code, 6) << file.err;
  EXPECT_NE(file.err.find("Read-only file system"), std::string::npos) << file.err;
  const RunResult store = run_cranio("atlas init " + (dir / "ro/store").string());
  EXPECT_EQ(store.exit_code, 6) << store.err;
}

TEST(EnvironmentErrors, AFullDiskDuringAnAtlasAddIsExit6AndTheStoreStaysAsItWas) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 3000;
  write_mesh(infant_head(o).mesh, dir / "h1.ply");
  o.seed = 2;
  o.width_mm = 116.0;
  write_mesh(infant_head(o).mesh, dir / "h2.ply");
  const Tmpfs small(dir / "small", "600k", false);
  if (!small.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (" << small.why() << "): run the suite as root";
  const std::string store = (dir / "small/store").string();
  ASSERT_EQ(run_cranio("atlas init " + store).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas add " + store + " " + (dir / "h1.ply").string() + " --age-months 4 --sex F").exit_code,
            0);
  // Fill the disk but for a few kB, then add: the new surface cannot be written.
  write_file(dir / "small/filler",
             std::string(static_cast<std::size_t>(fs::space(dir / "small").available) - 8192, 'x'));
  const RunResult r = run_cranio("atlas add " + store + " " + (dir / "h2.ply").string() + " --age-months 4 --sex F");
  EXPECT_EQ(r.exit_code, 6) << r.err;
  fs::remove(dir / "small/filler");
  const RunResult check = run_cranio("atlas check " + store);
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  const RunResult list = run_cranio("--json " + (dir / "l.json").string() + " atlas list " + store);
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(read_file(dir / "l.json").find("\"members\": 1"), std::string::npos) << read_file(dir / "l.json");
}

TEST(EnvironmentErrors, AMissingOutputFolderIsBadInputExit3) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 2000;
  write_mesh(infant_head(o).mesh, dir / "a.ply");
  const RunResult r = run_cranio("mesh convert " + (dir / "a.ply").string() + " " + (dir / "no/such/a.vtp").string());
  EXPECT_EQ(r.exit_code, 3) << r.err;
}

}  // namespace
}  // namespace cranio::test
