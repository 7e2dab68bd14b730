// `init_store`: an empty store, its catalog made under a temporary name and
// renamed, so that a folder has a complete catalog or none.
#include <cranio/atlas.h>
#include <cranio/core.h>
#include <cranio/core/durable.h>
#include <cranio/core/privacy.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "catalog.h"
#include "pseudonym_key.h"
#include "store_access.h"
#include "store_internal.h"
#include "stored_face.h"

namespace cranio {
namespace fs = std::filesystem;
using namespace atlas_detail;

namespace {

// The key file is made before the catalog: an init killed between the two
// finds it on its rerun and takes it.
PseudonymKey init_key(const std::string& folder, const PrivacyOptions& privacy, bool group) {
  const std::string file = key_file_path(folder, privacy);
  std::error_code ec;
  if (!fs::exists(file, ec)) write_key_file(file, {new_random_key()}, group, false);
  return PseudonymKey{read_key_file(file), {}};
}

// An empty catalog file with the store's file mode, before SQLite opens it:
// SQLite gives its journal the database file's mode.
void create_private_file(const fs::path& file, const fs::path& store) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, store_file_mode(store));
  if (fd < 0) throw_io_failure("cannot create the catalog", file.string(), errno);
  ::close(fd);
  protect_store_file(file, store);
}

}  // namespace

void init_store(const std::string& folder, const AtlasOptions& options, bool keep_face, const PrivacyOptions& privacy) {
  std::error_code ec;
  if (fs::exists(fs::path(folder) / "catalog.sqlite", ec))
    throw InputError("a store exists here already", ErrorContext(folder), "use it, or choose a new folder");
  if (fs::exists(folder, ec) && !fs::is_empty(folder, ec) && !left_by_an_interrupted_init(folder))
    throw InputError("the folder is not empty", ErrorContext(folder), "give a new or empty folder for the store");
  (void)bin_for(options.age_edges_months.front(), "F", options);  // validates the age edges
  make_store_root(folder, options.store);
  make_store_folder(fs::path(folder) / "bins", folder);
  make_store_folder(fs::path(folder) / "surfaces", folder);
  const PseudonymKey key = init_key(folder, privacy, !options.store.group.empty());
  // The catalog is built under a temporary name and renamed: a store either
  // has a complete catalog or none.
  const fs::path tmp = fs::path(folder) / "catalog.sqlite.partial";
  remove_quietly(tmp);
  remove_quietly(tmp.string() + "-journal");  // a stale journal must not be replayed onto the new file
  create_private_file(tmp, folder);
  {
    sqlite3* db = nullptr;
    if (sqlite3_open(tmp.string().c_str(), &db) != SQLITE_OK) {
      sqlite3_close(db);
      throw InputError("cannot create the catalog", ErrorContext(tmp.string()));
    }
    const std::string schema = R"(
      PRAGMA journal_mode = DELETE;
      CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
      CREATE TABLE subjects(key TEXT PRIMARY KEY, created TEXT NOT NULL);
      CREATE TABLE scans(hash TEXT PRIMARY KEY, subject TEXT NOT NULL REFERENCES subjects(key),
                         age_months REAL, sex TEXT, added TEXT NOT NULL);
      CREATE TABLE surfaces(hash TEXT PRIMARY KEY, scan TEXT NOT NULL REFERENCES scans(hash),
                            file TEXT NOT NULL, vertices INTEGER, faces INTEGER);
      CREATE TABLE bins(name TEXT PRIMARY KEY, sex TEXT NOT NULL, age_lo REAL, age_hi REAL,
                        members INTEGER NOT NULL, revision INTEGER NOT NULL, mesh_file TEXT NOT NULL,
                        mesh_sha256 TEXT NOT NULL, parameters TEXT NOT NULL, software_version TEXT,
                        updated TEXT NOT NULL, statistic TEXT NOT NULL);
      CREATE TABLE members(bin TEXT NOT NULL REFERENCES bins(name), position INTEGER NOT NULL,
                           scan TEXT NOT NULL REFERENCES scans(hash), surface TEXT NOT NULL REFERENCES surfaces(hash),
                           added TEXT NOT NULL, pose TEXT NOT NULL, PRIMARY KEY(bin, position));
      CREATE TABLE convergence(bin TEXT NOT NULL, position INTEGER NOT NULL, d_coordinate REAL, d_normal REAL,
                               d_mean REAL, d_gaussian REAL, registration_rms REAL, registration_converged INTEGER,
                               registration_iterations INTEGER, seconds REAL, PRIMARY KEY(bin, position));
    )";
    char* err = nullptr;
    const bool ok = sqlite3_exec(db, schema.c_str(), nullptr, nullptr, &err) == SQLITE_OK;
    sqlite3_free(err);
    const std::string meta = "INSERT INTO meta VALUES ('format', '" + std::to_string(kFormat) + "'), ('created', '" +
                             now_utc() + "'), ('software_version', '" + version() +
                             "'), ('pseudonym', 'hmac-sha256'), ('key_layers', '" + std::to_string(key.keys.size()) +
                             "'), ('key_check', '" + key_check_value(key) + "');";
    const bool ok2 = ok && sqlite3_exec(db, meta.c_str(), nullptr, nullptr, nullptr) == SQLITE_OK &&
                     atlas_detail::record_face_policy(db, keep_face, options);
    sqlite3_close(db);
    if (!ok2) throw InputError("cannot create the catalog", ErrorContext(tmp.string()));
  }
  durable_step(tmp, options.store);
  fs::rename(tmp, fs::path(folder) / "catalog.sqlite");
  durable_step(folder, options.store);
  Catalog c(folder, false, true, options.store);
  c.exec("PRAGMA journal_mode = WAL");
}

}  // namespace cranio
