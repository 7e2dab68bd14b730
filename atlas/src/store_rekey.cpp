// `rekey_store`: a store's pseudonyms hashed under a new key, in one
// transaction, after the key file holds that key (pseudonym_key.h).
#include <cranio/atlas.h>
#include <cranio/core/error.h>

#include <filesystem>
#include <vector>

#include "catalog.h"
#include "pseudonym_key.h"
#include "store_access.h"

namespace cranio {
namespace fs = std::filesystem;
using namespace atlas_detail;

namespace {

// Every stored key rehashed under each of `keys`, in order.
void rehash_rows(Catalog& c, const std::vector<std::string>& keys, RekeyResult& r) {
  std::vector<std::string> subjects;
  {
    Stmt q = c.stmt("SELECT key FROM subjects");
    while (q.step())
      if (is_subject_pseudonym(q.text(0))) subjects.push_back(q.text(0));
  }
  for (const std::string& old : subjects) {
    std::string now = old;
    for (const std::string& k : keys) now = rehash_subject(k, now);
    c.stmt("UPDATE subjects SET key = ? WHERE key = ?").bind(1, now).bind(2, old).step();
    Stmt n = c.stmt("SELECT COUNT(*) FROM scans WHERE subject = ?");
    n.bind(1, old);
    if (n.step()) r.scans += n.integer(0);
    c.stmt("UPDATE scans SET subject = ? WHERE subject = ?").bind(1, now).bind(2, old).step();
    ++r.subjects;
  }
  Stmt has = c.stmt("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'ingest_ledger'");
  if (!has.step()) return;
  std::vector<std::pair<std::string, std::string>> rows;
  {
    Stmt q = c.stmt("SELECT series_key, study_key FROM ingest_ledger");
    while (q.step()) rows.emplace_back(q.text(0), q.text(1));
  }
  for (const auto& [series, study] : rows) {
    std::string s = series, t = study;
    for (const std::string& k : keys) s = rehash_ledger(k, s), t = rehash_ledger(k, t);
    c.stmt("UPDATE ingest_ledger SET series_key = ?, study_key = ? WHERE series_key = ?")
        .bind(1, s)
        .bind(2, t)
        .bind(3, series)
        .step();
    ++r.ledger_rows;
  }
}

bool group_store(const std::string& store) {
  return (store_file_mode(store) & 070) != 0;
}

}  // namespace

RekeyResult rekey_store(const std::string& store, const PrivacyOptions& privacy, bool rotate,
                        const StoreOptions& options) {
  RekeyResult r;
  r.key_file = key_file_path(store, privacy);
  Catalog c(store, false, true, options);
  Transaction tx(c);
  const KeyRecord rec = read_key_record(c);
  const bool group = group_store(store);
  std::error_code ec;
  PseudonymKey key;
  std::vector<std::string> fresh;  // the keys the stored keys are rehashed under now
  if (rec.layers == 0) {
    r.migrated = true;
    if (!fs::exists(r.key_file, ec)) r.created_key_file = write_key_file(r.key_file, {new_random_key()}, group, false);
    key.keys = read_key_file(r.key_file);
    Stmt q = c.stmt("SELECT value FROM meta WHERE key = 'ledger_salt'");
    if (q.step()) key.legacy_salt = q.text(0);
    if (!key.legacy_salt.empty()) fresh = key.keys;  // without a salt no key was ever stored
  } else {
    if (!rotate)
      throw InputError("the store's pseudonyms are keyed already", ErrorContext(store),
                       "give --rotate to hash them under a new key as well");
    key = store_key(store, privacy);
    std::vector<std::string> keys = read_key_file(r.key_file);
    // A rotation that was killed before its commit left its key in the file.
    if (static_cast<int>(keys.size()) == rec.layers) {
      keys.push_back(new_random_key());
      write_key_file(r.key_file, keys, group, true);
    }
    fresh.assign(keys.begin() + rec.layers, keys.begin() + rec.layers + 1);
    key.keys.push_back(fresh.front());
  }
  rehash_rows(c, fresh, r);
  write_key_record(c, key);
  tx.commit();
  r.layers = static_cast<int>(key.keys.size());
  return r;
}

}  // namespace cranio
