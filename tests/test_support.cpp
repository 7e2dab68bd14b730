// The helpers of test_support.h.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "test_support.h"

namespace cranio::test {
namespace fs = std::filesystem;

ScratchDir::ScratchDir() {
  static std::atomic<int> counter{0};
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("cranio-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + std::to_string(rd()));
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string read_file(const fs::path& path) {
  std::error_code ec;
  return fs::exists(path, ec) ? read_file_bytes(path) : std::string();
}

namespace {
RunResult run_with(const std::string& prefix, const std::string& args, const fs::path& cwd) {
  ScratchDir capture;
  const fs::path out = capture / "stdout", err = capture / "stderr";
  std::string cmd;
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && ";
  cmd += prefix + std::string("'") + CRANIO_BINARY + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}
}  // namespace

RunResult run_cranio(const std::string& args, const fs::path& cwd) {
  return run_with("", args, cwd);
}

RunResult run_cranio_env(const std::string& env, const std::string& args) {
  return run_with(env + " ", args, {});
}

std::optional<int> run_cranio_killed_when(const std::vector<std::string>& args, const std::function<bool()>& until,
                                          std::chrono::milliseconds limit) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string bin = CRANIO_BINARY;
    argv.push_back(bin.data());
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  const auto end = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (std::chrono::steady_clock::now() < end && !until()) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return std::nullopt;
}

fs::path shared_data() {
  return CRANIO_SHARED_DATA_DIR;
}
bool has_shared_data() {
  return fs::exists(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp");
}

void check_in_chromium(const std::string& test_case, const fs::path& html, const fs::path& pdf, const fs::path& log) {
  std::string cmd = "node " + std::string(CRANIO_SOURCE_DIR) + "/tests/browser/report_test.mjs --case " + test_case +
                    " --html '" + html.string() + "'";
  if (!pdf.empty()) cmd += " --pdf '" + pdf.string() + "'";
  cmd += " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string text = read_file(log);
  std::printf("%s", text.c_str());
  if (WIFEXITED(status) && WEXITSTATUS(status) == 77) GTEST_SKIP() << text;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
  EXPECT_NE(text.find("all checks held"), std::string::npos);
}

bool tool_on_path(const std::string& tool) {
  return std::system(("command -v '" + tool + "' > /dev/null 2>&1").c_str()) == 0;
}

Mesh unit_cube() {
  Mesh m;
  m.V.resize(8, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1;
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 0, 3, 2,  // bottom (z = 0), normal -z
      4, 5, 6, 4, 6, 7,     // top, +z
      0, 1, 5, 0, 5, 4,     // front (y = 0), -y
      2, 3, 7, 2, 7, 6,     // back, +y
      1, 2, 6, 1, 6, 5,     // right (x = 1), +x
      3, 0, 4, 3, 4, 7;     // left, -x
  return m;
}

}  // namespace cranio::test
