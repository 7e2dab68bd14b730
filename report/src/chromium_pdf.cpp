// report.pdf: the HTML report printed by headless Chromium (Debian's
// `chromium`), A4 from the page's print style. Chromium runs with a fresh
// profile in a temporary folder, without its background networking, and is
// killed if it overruns the timeout. The page is cranio's own, so the
// sandbox (unavailable to root and in most containers) is turned off.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>
#include <cranio/report.h>
#include <chrono>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>
#include <vector>

extern char** environ;

namespace cranio {
namespace {

namespace fs = std::filesystem;

// A private temporary folder, removed with everything in it.
struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("cranio-chromium-" + std::to_string(rd()) + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last.substr(0, 300);
}

// Runs argv with stdout and stderr to `log`; the exit status, or -1 after
// killing it at the timeout.
int run_with_timeout(const std::vector<std::string>& args, const fs::path& log, double timeout_s) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw EnvironmentError("cannot start '" + args[0] + "' to print the PDF: " + std::strerror(rc), {},
                           "install Chromium (apt-get install chromium, or bash scripts/bootstrap), set [report.pdf] "
                           "chromium to its path, or leave out --pdf");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

void print_pdf(const fs::path& html, const fs::path& pdf, const PdfOptions& o) {
  if (!(o.timeout_s > 0)) throw InputError("timeout_s must be > 0", ErrorContext("", "", "[report.pdf] timeout_s"));
  const TempDir tmp;
  const fs::path out = tmp.path / "report.pdf", log = tmp.path / "chromium.log";
  const std::vector<std::string> args{o.chromium,
                                      "--headless",
                                      "--no-sandbox",
                                      "--disable-gpu",
                                      "--disable-background-networking",
                                      "--disable-component-update",
                                      "--disable-sync",
                                      "--no-first-run",
                                      "--user-data-dir=" + (tmp.path / "profile").string(),
                                      "--no-pdf-header-footer",
                                      "--print-to-pdf=" + out.string(),
                                      "file://" + fs::absolute(html).string()};
  const int status = run_with_timeout(args, log, o.timeout_s);
  std::error_code ec;
  if (status == -1)
    throw EnvironmentError("Chromium did not finish the PDF within " + std::to_string(o.timeout_s) + " s", {},
                           "raise [report.pdf] timeout_s, or leave out --pdf");
  if (status != 0 || fs::file_size(out, ec) == 0 || ec)
    throw EnvironmentError("Chromium could not print the PDF (exit " + std::to_string(status) + "): " + last_line(log),
                           {}, "check that '" + o.chromium + "' runs headless, or leave out --pdf");
  write_atomically(pdf, [&](const fs::path& t) { fs::copy_file(out, t, fs::copy_options::overwrite_existing); });
}

}  // namespace cranio
