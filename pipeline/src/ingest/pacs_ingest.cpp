// `cranio pacs ingest`: studies found by C-FIND, each study's series judged
// from one instance each, the chosen series retrieved into STORE/spool and
// ingested per batch by the folder ingest, so that the ledger, the order,
// the workers and resuming are exactly those of `cranio ingest`.
#include <cranio/core.h>
#include <cranio/ingest.h>

#include <algorithm>
#include <chrono>
#include <optional>

#include "retrieval_spool.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Candidate {
  const PacsSeries* series = nullptr;
  std::vector<std::string> instances;  // SOPInstanceUIDs, sorted
  std::string key;                     // ledger key of the content, as the folder ingest makes it
};

struct Context {
  const PacsIngestRequest& rq;
  const Run& run;
  PseudonymKey key;
  PacsIngestRun& out;
};

RetrieveRequest retrieval(const Context& cx, const PacsStudy& st, const PacsSeries& s, const fs::path& dir) {
  RetrieveRequest r;
  r.study_uid = st.study_uid;
  r.series_uid = s.series_uid;
  r.folder = dir.string();
  r.method = cx.rq.method;
  r.move_port = cx.rq.move_port;
  r.move_ae = cx.rq.move_ae;
  return r;
}

void count_refusals(const Context& cx, const RetrieveResult& r) {
  cx.out.refused_instances += r.refused_instances;
  cx.out.refused_associations += r.refused_associations;
}

// The series the folder ingest would take, judged from one retrieved
// instance each: the slice count from the PACS, spacing and coverage from
// SliceThickness. The full rules run again on the retrieved series.
std::optional<std::size_t> preselect(const Context& cx, const PacsStudy& st, const std::vector<Candidate>& cands,
                                     const fs::path& dir) {
  ArchiveStudy pseudo;
  std::vector<std::size_t> index_of;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    RetrieveRequest r = retrieval(cx, st, *cands[i].series, dir / ("sample" + std::to_string(i)));
    r.sop_instance_uid = cands[i].instances[cands[i].instances.size() / 2];
    count_refusals(cx, pacs_retrieve(cx.rq.pacs.node, r, cx.run.settings.pacs));
    ++cx.out.sampled_series;
    const ArchiveIndex ix = index_archive({r.folder});
    if (ix.studies.empty() || ix.studies.front().series.empty()) continue;
    ArchiveSeries s = ix.studies.front().series.front();
    const int n = static_cast<int>(cands[i].instances.size());
    const double step = std::isnan(s.series.slice_thickness_mm) ? cx.run.settings.selection.max_slice_spacing_mm
                                                                : s.series.slice_thickness_mm;
    s.series.slices = n;
    s.slice_spacing_mm = step;
    s.extent_mm = step * (n - 1);
    pseudo.series.push_back(std::move(s));
    index_of.push_back(i);
  }
  std::error_code ec;
  for (std::size_t i = 0; i < cands.size(); ++i) fs::remove_all(dir / ("sample" + std::to_string(i)), ec);
  const StudySelection sel = select_head_ct(pseudo, cx.run.settings.selection);
  if (sel.chosen < 0) return std::nullopt;
  return index_of[static_cast<std::size_t>(sel.chosen)];
}

// A study without a chosen series is keyed by its UID, not by its study
// key, so that a rotation's rehash of both keys still matches.
LedgerEntry study_row(const Context& cx, const PacsStudy& st, const std::string& study_key,
                      const std::string& series_key, bool chosen, LedgerState state, const std::string& code,
                      const std::string& reason) {
  LedgerEntry e;
  e.series_key = series_key.empty() ? ledger_key(cx.key, "pacs-study\n" + st.study_uid) : series_key;
  e.study_key = study_key;
  e.chosen = chosen;
  e.state = state;
  e.reason_code = code;
  e.reason = reason;
  return e;
}

// Retrieves the study's series to take into `dir`; returns false (with the
// ledger row written) when it is skipped or its retrieval fails.
bool fetch_study(const Context& cx, const PacsStudy& st, const std::string& key, const fs::path& dir) {
  std::vector<Candidate> cands;
  std::string chosen_key;
  try {
    for (const PacsSeries& s : st.series) {
      if (s.modality != "CT" || s.instances == 1) continue;  // not a volume: a scout, a report
      Candidate c{&s, pacs_find_instances(cx.rq.pacs.node, st.study_uid, s.series_uid, cx.run.settings.pacs), {}};
      if (c.instances.size() < 2) continue;
      c.key = series_ledger_key(cx.key, c.instances);
      cands.push_back(std::move(c));
    }
    const std::optional<std::size_t> pick = cands.empty() ? std::nullopt : preselect(cx, st, cands, dir);
    if (!pick) {
      record_ledger(cx.rq.store, {study_row(cx, st, key, "", false, LedgerState::Skipped, "no_eligible_series",
                                            "no eligible CT series (judged from one instance per series)")});
      ++cx.out.ingest.skipped;
      ++cx.out.ingest.skipped_by_reason["no_eligible_series"];
      return false;
    }
    chosen_key = cands[*pick].key;
    const auto t0 = Clock::now();
    RetrieveRequest whole = retrieval(cx, st, *cands[*pick].series, dir / "series");
    whole.sop_instance_uids = cands[*pick].instances;  // only these are taken
    count_refusals(cx, pacs_retrieve(cx.rq.pacs.node, whole, cx.run.settings.pacs));
    cx.out.retrieve_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++cx.out.retrieved_series;
    return true;
  } catch (const InputError& e) {
    record_ledger(cx.rq.store,
                  {study_row(cx, st, key, chosen_key, true, LedgerState::Failed, "retrieve_failed", e.problem())});
    ++cx.out.ingest.failed;
    ++cx.out.ingest.failed_by_reason["retrieve_failed"];
    return false;
  }
}

void ingest_batch(const Context& cx, std::vector<fs::path>& batch, const IngestProgressSink& progress) {
  if (batch.empty()) return;
  IngestRequest irq;
  irq.store = cx.rq.store;
  for (const fs::path& p : batch) irq.roots.push_back(p.string());
  IngestRun part = run_ingest(irq, cx.run, progress);
  part.studies = 0;  // counted by the caller
  accumulate(cx.out.ingest, part);
  std::error_code ec;
  for (const fs::path& p : batch) fs::remove_all(p, ec);
  batch.clear();
}

// Per study with a final outcome in the ledger, the row that decides it: the
// chosen series' row when the study has one (pending: not finished), else
// its skipped rows (no eligible series).
std::map<std::string, LedgerEntry> finished_studies(const std::string& store) {
  std::map<std::string, LedgerEntry> chosen, unchosen;
  for (LedgerEntry& e : read_ledger(store)) (e.chosen ? chosen : unchosen)[e.study_key] = std::move(e);
  std::map<std::string, LedgerEntry> out;
  for (auto& [key, e] : chosen)
    if (e.state != LedgerState::Pending) out[key] = std::move(e);
  for (auto& [key, e] : unchosen)
    if (!chosen.count(key) && e.state == LedgerState::Skipped) out[key] = std::move(e);
  return out;
}

}  // namespace

PacsIngestRun run_pacs_ingest(const PacsIngestRequest& rq, const Run& run, const IngestProgressSink& progress) {
  const auto t0 = Clock::now();
  PacsIngestRun out;
  std::error_code ec;
  if (!fs::exists(fs::path(rq.store) / "catalog.sqlite", ec)) {
    init_store(rq.store, run.settings.atlas, false, run.settings.privacy);
    out.ingest.created_store = true;
  }
  const Context cx{rq, run, store_key(rq.store, run.settings.privacy), out};
  run.info("querying the PACS");
  std::vector<std::pair<std::string, const PacsStudy*>> order;
  const std::vector<PacsStudy> studies = pacs_find(rq.pacs.node, rq.pacs.query, run.settings.pacs);
  for (const PacsStudy& s : studies) order.push_back({study_ledger_key(cx.key, s.study_uid), &s});
  // The folder ingest's order (plan_ingest): study date, then the unkeyed
  // hash of the study UID, so that batches merge as the whole folder would.
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.second->study_date != b.second->study_date
               ? a.second->study_date < b.second->study_date
               : sha256_hex(a.second->study_uid) < sha256_hex(b.second->study_uid);
  });
  const std::map<std::string, LedgerEntry> finished = finished_studies(rq.store);
  const RetrievalSpool spool(rq.store);
  std::vector<fs::path> batch;
  for (const auto& [key, study] : order) {
    const auto it = finished.find(key);
    const bool retry =
        it != finished.end() && it->second.state == LedgerState::Failed && run.settings.ingest.retry_failed;
    if (it != finished.end() && !retry) {
      const LedgerEntry& e = it->second;
      if (e.state == LedgerState::Added) ++out.ingest.already_done;
      if (e.state == LedgerState::Skipped) ++out.ingest.skipped_by_reason[e.reason_code], ++out.ingest.skipped;
      if (e.state == LedgerState::Failed) ++out.ingest.failed_by_reason[e.reason_code], ++out.ingest.failed;
      continue;
    }
    const fs::path dir = spool.study_folder(key);
    run.info("retrieving study " + key.substr(0, 8));
    if (fetch_study(cx, *study, key, dir))
      batch.push_back(dir);
    else
      fs::remove_all(dir, ec);  // a failed retrieval's instances
    if (static_cast<int>(batch.size()) >= std::max(1, run.settings.ingest.pacs_batch_studies))
      ingest_batch(cx, batch, progress);
  }
  ingest_batch(cx, batch, progress);
  out.ingest.studies = static_cast<int>(studies.size());
  out.ingest.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  out.ingest.peak_rss_mib = peak_rss_mib();
  return out;
}

}  // namespace cranio
