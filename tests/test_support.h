// Helpers shared by the tests: scratch folders, file bytes, running the CLI.
#pragma once

#include <cranio/core.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace cranio::test {

// A fresh folder under the system temp dir, removed when the test ends.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void write_file(const std::filesystem::path& path, const std::string& bytes);
std::string read_file(const std::filesystem::path& path);

struct RunResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs the cranio binary with `args` (a shell-quoted argument string).
RunResult run_cranio(const std::string& args, const std::filesystem::path& cwd = {});
// The same with environment assignments ("NAME=value ...") for the process.
RunResult run_cranio_env(const std::string& env, const std::string& args);
// Spawns cranio (output discarded) and kills it with SIGKILL as soon as
// `until` holds, or after `limit`, unless it ends first; returns its exit
// code when it ended by itself, else nullopt.
std::optional<int> run_cranio_killed_when(const std::vector<std::string>& args, const std::function<bool()>& until,
                                          std::chrono::milliseconds limit);

std::filesystem::path shared_data();  // ../shared/data of the checkout
bool has_shared_data();

// Runs tests/browser/report_test.mjs --case `test_case` on a page (and its
// PDF when `pdf` is not empty) in headless Chromium, its output in `log`;
// the test is skipped (with the reason) only when Chromium is not installed.
void check_in_chromium(const std::string& test_case, const std::filesystem::path& html,
                       const std::filesystem::path& pdf, const std::filesystem::path& log);

// Whether `tool` is an executable on PATH (bootstrap installs them all;
// a test that needs a missing one skips with a visible message).
bool tool_on_path(const std::string& tool);

// A small closed cube (8 vertices, 12 outward faces, side 1 mm).
Mesh unit_cube();

}  // namespace cranio::test
