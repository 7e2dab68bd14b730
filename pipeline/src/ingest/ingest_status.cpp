// The ingest ledger as a report (`cranio ingest status`) and the JSON forms
// of a run and of the ledger.
#include <cranio/ingest.h>

namespace cranio {

IngestStatus ingest_status(const std::string& store) {
  IngestStatus st;
  st.entries = read_ledger(store);
  st.series = static_cast<int>(st.entries.size());
  // Rows are ordered by study, the chosen series first: a study's state is
  // its chosen series' state, or skipped when it has none.
  for (std::size_t i = 0; i < st.entries.size();) {
    std::size_t j = i;
    while (j < st.entries.size() && st.entries[j].study_key == st.entries[i].study_key) ++j;
    ++st.studies;
    const LedgerEntry& first = st.entries[i];
    if (!first.chosen) {
      ++st.studies_by_state["skipped"];
      ++st.skipped_by_reason["no_eligible_series"];
    } else {
      const std::string state = ledger_state_name(first.state);
      ++st.studies_by_state[state];
      if (first.state == LedgerState::Skipped) ++st.skipped_by_reason[first.reason_code];
      if (first.state == LedgerState::Failed) ++st.failed_by_reason[first.reason_code];
      if (first.state == LedgerState::Added) {
        ++st.added_by_bin[first.bin];
        st.stage_seconds += first.seconds;
      }
    }
    i = j;
  }
  return st;
}

nlohmann::json stage_seconds_json(const StageSeconds& s) {
  return {
      {"read", s.read},  {"mask", s.mask}, {"surface", s.surface}, {"cleanup", s.cleanup}, {"register", s.registration},
      {"merge", s.merge}};
}

nlohmann::json ingest_run_json(const IngestRun& r) {
  nlohmann::json skipped = r.skipped_by_reason, failed = r.failed_by_reason;
  return {{"studies", r.studies},
          {"added", r.added},
          {"skipped", r.skipped},
          {"failed", r.failed},
          {"already_done", r.already_done},
          {"pending", r.pending},
          {"bins", r.added_by_bin},
          {"skipped_by_reason", skipped},
          {"failed_by_reason", failed},
          {"unreadable_files", r.plan.unreadable.size()},
          {"non_dicom_files", r.plan.non_dicom_files},
          {"files_scanned", r.plan.files_scanned},
          {"created_store", r.created_store},
          {"seconds", r.seconds},
          {"stage_seconds", stage_seconds_json(r.stage_seconds)},
          {"peak_rss_mib", r.peak_rss_mib}};
}

nlohmann::json ingest_status_json(const IngestStatus& st) {
  nlohmann::json rows = nlohmann::json::array();
  for (const LedgerEntry& e : st.entries)
    rows.push_back({{"study", e.study_key},
                    {"series", e.series_key},
                    {"chosen", e.chosen},
                    {"state", ledger_state_name(e.state)},
                    {"reason_code", e.reason_code},
                    {"reason", e.reason},
                    {"bin", e.bin},
                    {"slices", e.slices},
                    {"attempts", e.attempts},
                    {"updated", e.updated},
                    {"seconds", stage_seconds_json(e.seconds)}});
  return {{"studies", st.studies},
          {"series", st.series},
          {"studies_by_state", st.studies_by_state},
          {"skipped_by_reason", st.skipped_by_reason},
          {"failed_by_reason", st.failed_by_reason},
          {"bins", st.added_by_bin},
          {"stage_seconds", stage_seconds_json(st.stage_seconds)},
          {"entries", rows}};
}

}  // namespace cranio
