// Headless Chromium as a child process with a deadline (chromium.h).
#include "chromium.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cranio/core/error.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

extern char** environ;

namespace cranio::report_detail {
namespace {

namespace fs = std::filesystem;

constexpr int kPollMs = 50;  // how often the deadline is checked
constexpr std::size_t kMessageChars = 300;

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last.substr(0, kMessageChars);
}

// Runs argv, stdout to `out` and stderr to `log`; the exit status, or -1
// after killing it at the deadline.
int spawn_and_wait(const std::vector<std::string>& args, const fs::path& out, const fs::path& log, double timeout_s,
                   const std::string& without) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw EnvironmentError("cannot start '" + args[0] + "': " + std::strerror(rc), {},
                           "install Chromium (apt-get install chromium, or bash scripts/bootstrap), set "
                           "[report.chromium] executable to its path, or " +
                               without);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(kPollMs));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

TempDir::TempDir() {
  std::random_device rd;
  path_ = fs::temp_directory_path() / ("cranio-chromium-" + std::to_string(rd()) + std::to_string(::getpid()));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

ChromiumRun run_chromium(const ChromiumOptions& o, const std::vector<std::string>& arguments, const fs::path& page,
                         const fs::path& stdout_file, const TempDir& work, const std::string& without) {
  if (!(o.timeout_s > 0))
    throw InputError("timeout_s must be > 0", ErrorContext("", "", "[report.chromium] timeout_s"));
  std::vector<std::string> args{o.executable,
                                "--headless",
                                "--no-sandbox",
                                "--use-angle=swiftshader",
                                "--enable-unsafe-swiftshader",
                                "--disable-background-networking",
                                "--disable-component-update",
                                "--disable-sync",
                                "--no-first-run",
                                "--user-data-dir=" + (work.path() / "profile").string()};
  args.insert(args.end(), arguments.begin(), arguments.end());
  args.push_back("file://" + fs::absolute(page).string());
  const fs::path log = work.path() / "chromium.log";
  ChromiumRun run;
  run.status = spawn_and_wait(args, stdout_file, log, o.timeout_s, without);
  run.last_error = last_line(log);
  return run;
}

}  // namespace cranio::report_detail
