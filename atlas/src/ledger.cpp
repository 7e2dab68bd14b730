// The ingest ledger: one row per series seen by `cranio ingest`, in the
// store's catalog. Rows are keyed by keyed hashes of UIDs (ledger_key), so
// the catalog holds no UID, and a re-exported series (same SOPInstanceUIDs,
// other files) is known again.
#include <cranio/atlas.h>

#include "catalog.h"

namespace cranio {
namespace atlas_detail {

void ensure_ledger_schema(Catalog& c) {
  c.exec(R"(CREATE TABLE IF NOT EXISTS ingest_ledger(
      series_key TEXT PRIMARY KEY, study_key TEXT NOT NULL, chosen INTEGER NOT NULL, state TEXT NOT NULL,
      reason_code TEXT, reason TEXT, bin TEXT, slices INTEGER, attempts INTEGER, updated TEXT NOT NULL,
      seconds_read REAL, seconds_mask REAL, seconds_surface REAL, seconds_cleanup REAL,
      seconds_registration REAL, seconds_merge REAL))");
}

void upsert_ledger(Catalog& c, const LedgerEntry& e) {
  c.stmt(
       "INSERT INTO ingest_ledger(series_key, study_key, chosen, state, reason_code, reason, bin, slices, attempts, "
       "updated, seconds_read, seconds_mask, seconds_surface, seconds_cleanup, seconds_registration, seconds_merge) "
       "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?) ON CONFLICT(series_key) DO UPDATE SET study_key = excluded.study_key, "
       "chosen = excluded.chosen, state = excluded.state, reason_code = excluded.reason_code, reason = "
       "excluded.reason, bin = excluded.bin, slices = excluded.slices, attempts = excluded.attempts, updated = "
       "excluded.updated, seconds_read = excluded.seconds_read, seconds_mask = excluded.seconds_mask, "
       "seconds_surface = excluded.seconds_surface, seconds_cleanup = excluded.seconds_cleanup, "
       "seconds_registration = excluded.seconds_registration, seconds_merge = excluded.seconds_merge "
       "WHERE ingest_ledger.state <> 'added'")
      .bind(1, e.series_key)
      .bind(2, e.study_key)
      .bind(3, e.chosen ? 1 : 0)
      .bind(4, ledger_state_name(e.state))
      .bind(5, e.reason_code)
      .bind(6, e.reason)
      .bind(7, e.bin)
      .bind(8, e.slices)
      .bind(9, e.attempts)
      .bind(10, now_utc())
      .bind(11, e.seconds.read)
      .bind(12, e.seconds.mask)
      .bind(13, e.seconds.surface)
      .bind(14, e.seconds.cleanup)
      .bind(15, e.seconds.registration)
      .bind(16, e.seconds.merge)
      .step();
}

}  // namespace atlas_detail

namespace {

using atlas_detail::Catalog;

LedgerState parse_state(const std::string& s) {
  if (s == "added") return LedgerState::Added;
  if (s == "skipped") return LedgerState::Skipped;
  if (s == "failed") return LedgerState::Failed;
  return LedgerState::Pending;
}

bool has_ledger(Catalog& c) {
  atlas_detail::Stmt q = c.stmt("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'ingest_ledger'");
  return q.step();
}

}  // namespace

std::string ledger_state_name(LedgerState state) {
  switch (state) {
    case LedgerState::Added:
      return "added";
    case LedgerState::Skipped:
      return "skipped";
    case LedgerState::Failed:
      return "failed";
    case LedgerState::Pending:
      break;
  }
  return "pending";
}

void record_ledger(const std::string& folder, const std::vector<LedgerEntry>& entries) {
  Catalog c(folder, false, true);
  atlas_detail::Transaction tx(c);
  atlas_detail::ensure_ledger_schema(c);
  for (const LedgerEntry& e : entries) atlas_detail::upsert_ledger(c, e);
  tx.commit();
}

std::vector<LedgerEntry> read_ledger(const std::string& folder) {
  Catalog c(folder, false, false);
  std::vector<LedgerEntry> out;
  if (!has_ledger(c)) return out;
  atlas_detail::Stmt q = c.stmt(
      "SELECT series_key, study_key, chosen, state, reason_code, reason, bin, slices, attempts, updated, "
      "seconds_read, seconds_mask, seconds_surface, seconds_cleanup, seconds_registration, seconds_merge "
      "FROM ingest_ledger ORDER BY study_key, chosen DESC, series_key");
  while (q.step()) {
    LedgerEntry e;
    e.series_key = q.text(0);
    e.study_key = q.text(1);
    e.chosen = q.integer(2) != 0;
    e.state = parse_state(q.text(3));
    e.reason_code = q.text(4);
    e.reason = q.text(5);
    e.bin = q.text(6);
    e.slices = q.integer(7);
    e.attempts = q.integer(8);
    e.updated = q.text(9);
    e.seconds = {q.real(10), q.real(11), q.real(12), q.real(13), q.real(14), q.real(15)};
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace cranio
