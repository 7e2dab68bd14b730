#include "store_access.h"

#include <cranio/core/error.h>
#include <grp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace cranio::atlas_detail {
namespace fs = std::filesystem;

namespace {

constexpr mode_t kGroupBits = S_IRWXG;

bool group_store(const fs::path& store) {
  struct stat st {};
  return ::stat(store.c_str(), &st) == 0 && (st.st_mode & kGroupBits) != 0;
}

mode_t folder_mode(bool group) {
  return group ? (S_ISGID | S_IRWXU | S_IRWXG) : S_IRWXU;
}

[[noreturn]] void cannot_make(const fs::path& store, const std::string& cause, const std::string& hint) {
  throw EnvironmentError("cannot create the store folder (" + cause + ")", ErrorContext(store.string()), hint);
}

// The nearest existing ancestor must be a folder: under a file, or under
// a folder that cannot exist, the store cannot be made.
void require_folder_ancestor(const fs::path& store) {
  std::error_code ec;
  for (fs::path p = fs::absolute(store, ec).parent_path(); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec))
        cannot_make(store, p.string() + " is a file, not a folder", "choose a store path whose parents are folders");
      return;
    }
    if (p == p.parent_path()) return;
  }
}

void set_group(const fs::path& store, const std::string& group) {
  struct group* g = ::getgrnam(group.c_str());
  if (g == nullptr)
    throw EnvironmentError("no group named " + group + " on this machine", ErrorContext("", "", "[atlas.store] group"),
                           "create the group, or leave [atlas.store] group empty for a store only its owner reads");
  if (::chown(store.c_str(), static_cast<uid_t>(-1), g->gr_gid) != 0)
    cannot_make(store, "cannot give it to group " + group + ": " + std::strerror(errno),
                "make the store as a member of that group");
}

}  // namespace

void make_store_root(const fs::path& store, const StoreOptions& s) {
  require_folder_ancestor(store);
  std::error_code ec;
  const fs::path parent = fs::absolute(store, ec).parent_path();
  fs::create_directories(parent, ec);
  if (ec) cannot_make(store, ec.message(), "choose a folder you can write, on a file system that takes new folders");
  const bool group = !s.group.empty();
  if (::mkdir(store.c_str(), folder_mode(group)) != 0 && errno != EEXIST)
    cannot_make(store, std::strerror(errno),
                errno == EACCES || errno == EPERM ? "choose a folder you can write, or ask for permission"
                                                  : "choose a folder you can write, on a file system that takes new "
                                                    "folders");
  if (!fs::is_directory(store, ec)) cannot_make(store, "a file has that name", "choose a new or empty folder");
  if (group) set_group(store, s.group);
  if (::chmod(store.c_str(), folder_mode(group)) != 0) cannot_make(store, std::strerror(errno), "check its owner");
}

void make_store_folder(const fs::path& dir, const fs::path& store) {
  std::error_code ec;
  const mode_t mode = folder_mode(group_store(store));
  if (!fs::is_directory(dir, ec)) {
    if (dir.has_parent_path() && dir.parent_path() != store) make_store_folder(dir.parent_path(), store);
    if (::mkdir(dir.c_str(), mode) != 0 && errno != EEXIST)
      throw_io_failure("cannot create a folder in the store", dir.string(), errno);
  }
  if (::chmod(dir.c_str(), mode) != 0) throw_io_failure("cannot set the folder's access", dir.string(), errno);
}

unsigned store_file_mode(const fs::path& store) {
  return group_store(store) ? (S_IRUSR | S_IWUSR | S_IRGRP | S_IWGRP) : (S_IRUSR | S_IWUSR);
}

void protect_store_file(const fs::path& file, const fs::path& store) {
  if (::chmod(file.c_str(), store_file_mode(store)) != 0)
    throw_io_failure("cannot set the file's access", file.string(), errno);
}

std::vector<std::string> open_to_others(const fs::path& store) {
  std::vector<std::string> out;
  std::error_code ec;
  const auto check = [&](const fs::path& p) {
    // An add's staged files (and write_mesh's temporaries of them) get the
    // store's mode once written; a kill -9 mid-write leaves them as the
    // umask made them. They are orphans, counted as such, inside the
    // store's private folder, and the next add removes them.
    const std::string name = p.filename().string();
    if (name.rfind(".incoming-", 0) == 0 || name.rfind("..incoming-", 0) == 0) return;
    struct stat st {};
    if (::lstat(p.c_str(), &st) == 0 && (st.st_mode & S_IRWXO) != 0 && !S_ISLNK(st.st_mode))
      out.push_back(p == store ? std::string(".") : fs::relative(p, store, ec).string());
  };
  check(store);
  for (fs::recursive_directory_iterator it(store, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec))
    check(it->path());
  return out;
}

}  // namespace cranio::atlas_detail

namespace cranio {

void make_store_subfolder(const std::string& store, const std::filesystem::path& relative) {
  atlas_detail::make_store_folder(std::filesystem::path(store) / relative, store);
}

}  // namespace cranio
