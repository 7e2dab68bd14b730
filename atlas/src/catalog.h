// The store's SQLite catalog: a connection, statements with typed binding
// and transactions (private to the atlas stage; store.cpp, ledger.cpp).
#pragma once

#include <sqlite3.h>

#include <cranio/atlas.h>
#include <cranio/core/error.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

namespace cranio::atlas_detail {

namespace fs = std::filesystem;

// Format 2 added bins.statistic (which spread each revision holds).
inline constexpr int kFormat = 2;

inline std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// A failed SQLite call: EnvironmentError (exit 6) when the machine is to
// blame (the store busy past the lock timeout, a full disk, no permission,
// a read-only or failing file system), else InputError (a damaged store).
[[noreturn]] inline void throw_catalog_failure(sqlite3* db, int rc, const std::string& what, const fs::path& file) {
  const int primary = rc & 0xff;
  const std::string detail = what + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc));
  if (primary == SQLITE_BUSY || primary == SQLITE_LOCKED)
    throw EnvironmentError(
        "the store is busy: another cranio process has held its write lock past the timeout (" + detail + ")",
        ErrorContext(file.string()),
        "wait for it to finish, look for a hung cranio process, or raise [atlas.store] "
        "busy_timeout_s");
  if (primary == SQLITE_FULL)
    throw EnvironmentError("the disk is full (" + detail + ")", ErrorContext(file.string()), "free disk space");
  if (primary == SQLITE_READONLY || primary == SQLITE_PERM || primary == SQLITE_CANTOPEN || primary == SQLITE_IOERR)
    throw EnvironmentError("the catalog cannot be written (" + detail + ")", ErrorContext(file.string()),
                           "check the store's permissions, its file system and free disk space");
  throw InputError("the catalog cannot be used (" + detail + ")", ErrorContext(file.string()),
                   "the store is damaged; restore it from a backup or rebuild it with cranio atlas init and add");
}

// RAII statement with typed binding.
class Stmt {
 public:
  Stmt(sqlite3* db, const std::string& sql, const std::string& store) : db_(db), store_(store) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) fail("prepare");
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), -1, SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& bind(int i, int v) {
    sqlite3_bind_int(s_, i, v);
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail("step");
    return false;
  }
  std::string text(int c) {
    const auto* p = sqlite3_column_text(s_, c);
    return p ? reinterpret_cast<const char*>(p) : "";
  }
  double real(int c) { return sqlite3_column_double(s_, c); }
  bool null(int c) { return sqlite3_column_type(s_, c) == SQLITE_NULL; }
  int integer(int c) { return sqlite3_column_int(s_, c); }

 private:
  [[noreturn]] void fail(const char* what) {
    throw_catalog_failure(db_, sqlite3_errcode(db_), what, fs::path(store_) / "catalog.sqlite");
  }
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
  std::string store_;
};

class Catalog {
 public:
  // Writers pass the store options: how long to wait for another writer,
  // and whether commits are synced (PRAGMA synchronous = FULL).
  Catalog(const std::string& folder, bool create, bool write, const StoreOptions& store = {}) : folder_(folder) {
    const fs::path file = fs::path(folder) / "catalog.sqlite";
    std::error_code ec;
    if (!create && !fs::exists(file, ec))
      throw InputError("not a cranio atlas store (no catalog.sqlite)", ErrorContext(folder),
                       "create one with: cranio atlas init " + folder);
    const int flags = write ? (SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0)) : SQLITE_OPEN_READONLY;
    sqlite3* opened = nullptr;
    const int rc = sqlite3_open_v2(file.string().c_str(), &opened, flags, nullptr);
    handle_.reset(opened);  // owned at once: closed when this constructor throws, even after a failed open
    db_ = opened;
    if (rc != SQLITE_OK)
      throw InputError(std::string("cannot open the catalog (") + sqlite3_errmsg(db_) + ")",
                       ErrorContext(file.string()));
    sqlite3_busy_timeout(db_, static_cast<int>(std::clamp(store.busy_timeout_s, 0.0, 86400.0) * 1000.0));
    if (!create) {
      // A damaged or foreign file fails here with a clear message.
      Stmt s(db_, "SELECT value FROM meta WHERE key = 'format'", folder_);
      if (!s.step()) throw InputError("the catalog has an unknown format", ErrorContext(file.string()));
      if (s.text(0) == "1")
        throw InputError(
            "the store was made by an earlier cranio (catalog format 1), whose spread is biased low",
            ErrorContext(file.string()),
            "make a new store with cranio atlas init and add the members again; this one is left as it is");
      if (s.text(0) != std::to_string(kFormat))
        throw InputError("the catalog has an unknown format", ErrorContext(file.string()));
    }
    if (write) exec(store.fsync ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = OFF");
  }
  Catalog(const Catalog&) = delete;
  Catalog& operator=(const Catalog&) = delete;
  void exec(const std::string& sql) {
    const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr);
    if (rc != SQLITE_OK) throw_catalog_failure(db_, rc, "update", fs::path(folder_) / "catalog.sqlite");
  }
  Stmt stmt(const std::string& sql) { return Stmt(db_, sql, folder_); }
  [[nodiscard]] const std::string& folder() const { return folder_; }

 private:
  struct Close {
    void operator()(sqlite3* db) const { sqlite3_close_v2(db); }  // v2: also with statements still open
  };
  std::unique_ptr<sqlite3, Close> handle_;
  sqlite3* db_ = nullptr;  // handle_.get()
  std::string folder_;
};

// The transaction is rolled back unless committed (exceptions included).
class Transaction {
 public:
  explicit Transaction(Catalog& c) : c_(c) { c_.exec("BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) rollback();
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() {
    c_.exec("COMMIT");
    done_ = true;
  }

 private:
  void rollback() {
    try {
      c_.exec("ROLLBACK");
    } catch (const Error&) {
      // A bad or failing disk (EnvironmentError) included: the connection
      // closes next, and SQLite rolls back an open transaction itself.
    }
  }
  Catalog& c_;
  bool done_ = false;
};

// The ledger's table, made on first use (stores made before it have none).
void ensure_ledger_schema(Catalog& c);
// Inserts or updates one row inside the caller's transaction; added rows stay.
void upsert_ledger(Catalog& c, const LedgerEntry& e);

}  // namespace cranio::atlas_detail
