#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>

#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <fstream>
#include <sstream>
#include <system_error>

namespace cranio {
namespace fs = std::filesystem;

namespace {
fs::path temporary_beside(const fs::path& target) {
  // pid + per-process counter: unique among concurrent writers of one target.
  static std::atomic<unsigned> counter{0};
  const auto name = "." + target.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                    std::to_string(counter.fetch_add(1));
  return target.parent_path() / name;
}
}  // namespace

void write_atomically(const fs::path& target, const std::function<void(const fs::path& tmp)>& write) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw InputError("output folder does not exist", {parent.string()}, "create it first or choose another path");
  if (fs::is_directory(target, ec))
    throw InputError("output path is a folder", {target.string()}, "name a file instead");
  const fs::path tmp = temporary_beside(target);
  try {
    write(tmp);
  } catch (const std::exception&) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    const int e = ec.value();
    fs::remove(tmp, ec);
    throw_io_failure("cannot move the finished file into place", target.string(), e);
  }
}

void write_text_atomically(const fs::path& target, std::string_view contents) {
  write_atomically(target, [&](const fs::path& tmp) {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw_io_failure("cannot write the file", target.string(), errno);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) throw_io_failure("cannot write the file", target.string(), errno);
  });
}

std::string read_file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open for reading", {path.string()}, "check that the file exists and is readable");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError("read failed", {path.string()}, "check the disk and the file");
  return s.str();
}

}  // namespace cranio
