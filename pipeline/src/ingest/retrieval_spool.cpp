#include "retrieval_spool.h"

#include <cranio/atlas.h>
#include <cranio/core/error.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <system_error>

namespace cranio {
namespace fs = std::filesystem;

namespace {

constexpr const char* kLock = ".lock";
// A folder without its lock file is one being made; older than this, one
// whose run was killed while it was being made.
constexpr auto kMakingGrace = std::chrono::minutes(1);

// Whether no live run holds the folder: its lock can be taken.
bool abandoned(const fs::path& dir) {
  std::error_code ec;
  const fs::path lock = dir / kLock;
  if (!fs::exists(lock, ec)) {
    const auto age = fs::file_time_type::clock::now() - fs::last_write_time(dir, ec);
    return !ec && age > kMakingGrace;
  }
  const int fd = ::open(lock.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

}  // namespace

RetrievalSpool::RetrievalSpool(const std::string& store) : root_(fs::path(store) / "spool") {
  make_store_subfolder(store, "spool");
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(root_, ec))
    if (abandoned(e.path())) fs::remove_all(e.path(), ec);
  dir_ = root_ / ("run-" + std::to_string(::getpid()));
  fs::remove_all(dir_, ec);  // a killed run of this pid's earlier life
  make_store_subfolder(store, fs::path("spool") / dir_.filename());
  lock_fd_ = ::open((dir_ / kLock).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0600);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX) != 0)
    throw_io_failure("cannot lock the retrieval spool", dir_.string(), errno);
}

RetrievalSpool::~RetrievalSpool() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
  if (lock_fd_ >= 0) ::close(lock_fd_);
  fs::remove(root_, ec);  // only when empty: no other run is spooling
}

fs::path RetrievalSpool::study_folder(const std::string& key) const {
  return dir_ / key.substr(0, 16);
}

}  // namespace cranio
