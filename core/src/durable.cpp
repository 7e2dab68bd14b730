#include <cranio/core/durable.h>
#include <cranio/core/error.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>

namespace cranio {
namespace {

void sync_path(const std::filesystem::path& path, int flags, const char* what) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) throw_io_failure(std::string("cannot open to sync ") + what, path.string(), errno);
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  if (rc != 0) throw_io_failure(std::string("cannot sync ") + what + " to disk", path.string(), e);
}

// The process's crash point and the steps done so far (relaxed: one
// writer thread per update; the count only has to be exact per process).
std::atomic<int> g_crash_at{0};
std::atomic<int> g_steps{0};

}  // namespace

void sync_file(const std::filesystem::path& file) {
  sync_path(file, O_RDONLY, "the file");
}

void sync_folder(const std::filesystem::path& folder) {
  sync_path(folder, O_RDONLY | O_DIRECTORY, "the folder");
}

void crash_point() {
  const int at = g_crash_at.load(std::memory_order_relaxed);
  if (at > 0 && g_steps.fetch_add(1, std::memory_order_relaxed) + 1 == at) std::_Exit(kCrashPointExitCode);
}

void set_crash_point(int step) {
  g_steps.store(0, std::memory_order_relaxed);
  g_crash_at.store(step, std::memory_order_relaxed);
}

}  // namespace cranio
