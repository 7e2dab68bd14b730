// A durable store. An `atlas add` is ended, as a power
// loss would end it, right after each of its write and fsync steps in turn
// (CRANIO_TEST_CRASH_AT, core/durable.h); after each, the store opens
// consistent and holds the old state or the new one, never a mix, and the
// same add can be run again to completion. A writer that waits for the
// write lock past [atlas.store] busy_timeout_s exits 6.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include <cranio/atlas.h>
#include <cranio/io.h>
#include <cranio/synth.h>

#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

fs::path small_head(const ScratchDir& dir, int seed) {
  HeadOptions o;
  o.vertices = 2000;
  o.seed = seed;
  o.length_mm = 134.0 + seed;
  const fs::path f = dir / ("head_" + std::to_string(seed) + ".ply");
  write_mesh(infant_head(o).mesh, f);
  return f;
}

int members_of(const fs::path& store) {
  for (const BinSummary& b : list_store(store.string()))
    if (b.name == "F_3-6m") return b.members;
  return 0;
}

// Crashes the add of `head` into a copy of `base` at every step in turn;
// returns how many steps the add has. `before`: members in `base`.
int crash_at_every_step(const ScratchDir& dir, const fs::path& base, const fs::path& head, int before) {
  const std::string add = "atlas add " + q(dir / "store") + " " + q(head) + " --age-months 4 --sex F";
  for (int step = 1; step < 100; ++step) {
    const fs::path store = dir / "store";
    fs::remove_all(store);
    fs::copy(base, store, fs::copy_options::recursive);
    const RunResult r = run_cranio_env("CRANIO_TEST_CRASH_AT=" + std::to_string(step), add);
    if (r.exit_code == 0) return step - 1;  // the add has fewer steps: it finished
    EXPECT_EQ(r.exit_code, kCrashPointExitCode) << "step " << step << ": " << r.err;
    const CheckReport check = check_store(store.string());
    EXPECT_TRUE(check.consistent) << "step " << step << ": " << (check.problems.empty() ? "" : check.problems[0]);
    const int now = members_of(store);
    EXPECT_TRUE(now == before || now == before + 1) << "step " << step << ": " << now << " members";
    if (now > 0) {
      EXPECT_NO_THROW(load_atlas(store.string(), "F_3-6m")) << "step " << step;
    }
    // The same add again: it completes, or says the scan has landed.
    const RunResult again = run_cranio(add);
    EXPECT_EQ(again.exit_code, now == before ? 0 : 3) << "step " << step << ": " << again.err;
    EXPECT_EQ(members_of(store), before + 1) << "step " << step;
    const CheckReport after = check_store(store.string());
    EXPECT_TRUE(after.consistent) << "step " << step;
    EXPECT_EQ(after.orphan_files, 0) << "step " << step << ": the next add removes what the ended one left";
  }
  ADD_FAILURE() << "the add never finished";
  return 0;
}

TEST(StoreDurability, AnAddEndedAtAnyStepLeavesTheOldOrTheNewState) {
  ScratchDir dir;
  const fs::path first = small_head(dir, 1), second = small_head(dir, 2);
  const fs::path empty = dir / "empty", one = dir / "one";
  ASSERT_EQ(run_cranio("atlas init " + q(empty)).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas init " + q(one)).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas add " + q(one) + " " + q(first) + " --age-months 4 --sex F").exit_code, 0);
  // The first member makes the bin; the second merges into it and replaces
  // its revision file.
  const int steps_new_bin = crash_at_every_step(dir, empty, first, 0);
  const int steps_merge = crash_at_every_step(dir, one, second, 1);
  std::printf("crash points: %d steps in the first add, %d in the second\n", steps_new_bin, steps_merge);
  // Steps: the staged surface synced; the staged revision synced; the
  // revision renamed into place and its folder synced; (a new bin: bins/
  // synced); the surface renamed and surfaces/ synced; the rows written;
  // COMMIT; the replaced revision removed.
  EXPECT_EQ(steps_new_bin, 8);
  EXPECT_EQ(steps_merge, 7);
}

// A writer removes the revision it replaced right after its commit; a
// reader that read the old row meanwhile loads the new revision instead of
// failing on the missing file.
TEST(StoreDurability, ReadersSeeOneWholeRevisionWhileAddsLand) {
  ScratchDir dir;
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas add " + q(store) + " " + q(small_head(dir, 1)) + " --age-months 4 --sex F").exit_code, 0);
  std::string adds;
  for (int seed = 2; seed <= 5; ++seed)
    adds += "'" + std::string(CRANIO_BINARY) + "' atlas add " + q(store) + " " + q(small_head(dir, seed)) +
            " --age-months 4 --sex F > /dev/null 2>&1; ";
  const std::string done = (dir / "done").string();
  ASSERT_EQ(std::system(("(" + adds + "touch '" + done + "') &").c_str()), 0);
  int loads = 0, failures = 0, last_members = 1;
  std::string first_failure;
  while (!fs::exists(done)) {
    try {
      const Atlas a = load_atlas(store.string(), "F_3-6m");
      EXPECT_GE(a.members, last_members);  // never an older revision after a newer one
      last_members = a.members;
      ++loads;
    } catch (const InputError& e) {
      if (failures++ == 0) first_failure = e.what();
    }
  }
  std::printf("%d loads while 4 adds landed, %d failed\n", loads, failures);
  EXPECT_EQ(failures, 0) << first_failure;
  EXPECT_GT(loads, 10);
  EXPECT_EQ(load_atlas(store.string(), "F_3-6m").members, 5);
}

// What a kill -9 leaves mid-write: a staged file and write_mesh's temporary
// of one, named by a process that has ended; a live process's staged file
// stays. (The names follow atlas/src/store_leftovers.cpp.)
TEST(StoreDurability, TidyRemovesWhatEndedWritersStagedAndKeepsALiveOnesFiles) {
  ScratchDir dir;
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas add " + q(store) + " " + q(small_head(dir, 1)) + " --age-months 4 --sex F").exit_code, 0);
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);  // its pid names no process now
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::string h(host);
  for (char& ch : h)
    if (ch == '-' || ch == '/') ch = '_';
  const std::string dead = ".incoming-" + h + "-" + std::to_string(child) + "-7";
  const std::string live = ".incoming-" + h + "-" + std::to_string(getpid()) + "-7";
  const fs::path bin = store / "bins" / "F_3-6m";
  for (const fs::path& f : {bin / (dead + ".vtp"), bin / ("." + dead + ".vtp.tmp.1.1"),
                            store / "surfaces" / (dead + ".ply"), bin / (live + ".vtp")})
    std::ofstream(f) << "partial";
  EXPECT_EQ(check_store(store.string()).orphan_files, 4);
  EXPECT_EQ(tidy_store(store.string()), 3);
  EXPECT_TRUE(fs::exists(bin / (live + ".vtp"))) << "a running writer's staged file is kept";
  EXPECT_EQ(check_store(store.string()).orphan_files, 1);
}

TEST(StoreDurability, AWriterWaitingPastTheBusyTimeoutExits6) {
  ScratchDir dir;
  const fs::path head = small_head(dir, 1), store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  write_file(dir / "short.toml", "[atlas.store]\nbusy_timeout_s = 1.0\n");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((store / "catalog.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);  // another writer
  const RunResult r = run_cranio("--config " + q(dir / "short.toml") + " atlas add " + q(store) + " " + q(head) +
                                 " --age-months 4 --sex F");
  sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  EXPECT_EQ(r.exit_code, 6) << r.err;
  EXPECT_NE(r.err.find("the store is busy"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("busy_timeout_s"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // Nothing half-written: the store is as it was, and the add now succeeds.
  EXPECT_EQ(check_store(store.string()).orphan_files, 0);
  EXPECT_EQ(members_of(store), 0);
  EXPECT_EQ(run_cranio("atlas add " + q(store) + " " + q(head) + " --age-months 4 --sex F").exit_code, 0);
}

// How many fsync and fdatasync calls the process made, from strace's log.
int sync_calls(const fs::path& log) {
  std::istringstream in(read_file(log));
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.find("fsync(") != std::string::npos || line.find("fdatasync(") != std::string::npos) ++n;
  return n;
}

// [atlas.store] fsync is what the kernel sees: the durable add syncs its
// files, their folders and SQLite's commit; a scratch store (fsync = false)
// syncs nothing at all. Counted with strace.
TEST(StoreDurability, FsyncOnSyncsEveryStepAndFsyncOffSyncsNothing) {
  if (std::system("strace -f -qq -e trace=fsync -o /dev/null true > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "SKIPPED: strace missing or not allowed to trace here (bootstrap installs it)";
  ScratchDir dir;
  const fs::path on = dir / "on", off = dir / "off";
  write_file(dir / "off.toml", "[atlas.store]\nfsync = false\n");
  const std::string scratch = "--config " + q(dir / "off.toml") + " ";
  ASSERT_EQ(run_cranio("atlas init " + q(on)).exit_code, 0);
  ASSERT_EQ(run_cranio(scratch + "atlas init " + q(off)).exit_code, 0);
  // LeakSanitizer cannot run under ptrace: off for the traced add in the
  // sanitizer build (an unknown variable elsewhere).
  const std::string trace = "ASAN_OPTIONS=\"$ASAN_OPTIONS:detect_leaks=0\" strace -f -qq -e trace=fsync,fdatasync -o ";
  for (int seed = 1; seed <= 2; ++seed) {  // a new bin, then a merge
    const std::string head = " " + q(small_head(dir, seed)) + " --age-months 4 --sex F";
    const fs::path on_log = dir / ("on" + std::to_string(seed)), off_log = dir / ("off" + std::to_string(seed));
    ASSERT_EQ(run_cranio_env(trace + q(on_log), "atlas add " + q(on) + head).exit_code, 0);
    ASSERT_EQ(run_cranio_env(trace + q(off_log), scratch + "atlas add " + q(off) + head).exit_code, 0);
    // At least the surface, the revision, their folders and the commit.
    EXPECT_GE(sync_calls(on_log), 5) << "add " << seed;
    EXPECT_EQ(sync_calls(off_log), 0) << "add " << seed << ": " << read_file(off_log);
  }
  EXPECT_EQ(members_of(on), 2);
  EXPECT_EQ(members_of(off), 2);
  EXPECT_TRUE(check_store(off.string()).consistent);
}

}  // namespace
}  // namespace cranio::test
