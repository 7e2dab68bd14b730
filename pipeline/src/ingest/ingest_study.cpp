// One study's chosen series through ingest: the ledger rows it gets, its
// extraction (every failure a reason) and its merge into the bin. Shared by
// run_ingest's workers and the workflow's per-study steps (ingest_steps.cpp),
// so both give the same surfaces, ledger rows and atlas revisions.
#include <cranio/core.h>
#include <omp.h>

#include <new>

#include "ingest_internal.h"

namespace cranio::ingest_detail {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

Todo classify(const PlannedStudy& p, bool retry_failed) {
  if (p.chosen < 0 || p.bin.empty()) return Todo::Skipped;
  switch (p.previous) {
    case LedgerState::Added:
      return Todo::AlreadyDone;
    case LedgerState::Skipped:
      return Todo::Skipped;
    case LedgerState::Failed:
      return retry_failed ? Todo::Process : Todo::Failed;
    case LedgerState::Pending:
      break;
  }
  return Todo::Process;
}

void tally(const PlannedStudy& p, Todo t, IngestRun& out) {
  switch (t) {
    case Todo::AlreadyDone:
      ++out.already_done;
      break;
    case Todo::Skipped:
      ++out.skipped;
      ++out.skipped_by_reason[p.reason_code];
      break;
    case Todo::Failed:
      ++out.failed;
      ++out.failed_by_reason[p.reason_code];
      break;
    case Todo::Process:
      break;
  }
}

LedgerEntry row(const PlannedStudy& p, const PlannedSeries& s, bool chosen) {
  LedgerEntry e;
  e.series_key = s.key;
  e.study_key = p.key;
  e.chosen = chosen;
  e.slices = s.slices;
  e.bin = p.bin;
  if (!chosen) {
    e.state = LedgerState::Skipped;
    e.reason_code = s.verdict.reason_code;
    e.reason = s.verdict.reason;
  } else if (p.bin.empty()) {
    e.state = LedgerState::Skipped;
    e.reason_code = p.reason_code;
    e.reason = p.reason;
  }
  return e;
}

// The rows this run writes before processing: every series of every study
// not finished in an earlier run (finished rows are left as they are).
std::vector<LedgerEntry> plan_rows(const IngestPlan& plan, bool retry_failed) {
  std::vector<LedgerEntry> rows;
  for (const PlannedStudy& p : plan.studies) {
    const Todo todo = classify(p, retry_failed);
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const bool chosen = static_cast<int>(i) == p.chosen;
      if (chosen && (todo == Todo::AlreadyDone || todo == Todo::Failed || (todo == Todo::Skipped && p.in_ledger)))
        continue;
      rows.push_back(row(p, p.series[i], chosen));
    }
  }
  return rows;
}

// Readers name the slice files they blame; archive file names may be UIDs
// or patient names, so the ledger says "file #k" (k: the file's place in
// the series sorted by path) instead.
namespace {

// The calling thread's OpenMP thread count for a scope (n <= 0: unchanged).
class ScopedOmpThreads {
 public:
  explicit ScopedOmpThreads(int n) : before_(omp_get_max_threads()) {
    if (n > 0) omp_set_num_threads(n);
  }
  ~ScopedOmpThreads() { omp_set_num_threads(before_); }
  ScopedOmpThreads(const ScopedOmpThreads&) = delete;
  ScopedOmpThreads& operator=(const ScopedOmpThreads&) = delete;

 private:
  int before_;
};

std::string without_file_names(std::string message, const std::vector<std::string>& files) {
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string name = fs::path(files[k]).filename().string();
    if (name.size() < 3) continue;
    for (std::size_t at = message.find(name); at != std::string::npos; at = message.find(name, at))
      message.replace(at, name.size(), "file #" + std::to_string(k + 1));
  }
  return message;
}

}  // namespace

// One chosen series to a surface; every failure becomes a reason, so that
// nothing escapes the worker thread.
Extracted extract(const PlannedSeries& s, const std::string& label, const Run& run) {
  Extracted out;
  try {
    const auto t0 = Clock::now();
    VolumeRead read = read_dicom_series(s.files, label, volume_read_options(run.settings));
    out.seconds.read = read.seconds;
    out.content_hash = scan_content_hash("", &read);  // of the series as stored, not of its working grid
    WorkingGrid grid = working_grid(read.volume, run.settings.ingest_working_grid);
    if (grid.factors != std::array<int, 3>{1, 1, 1}) read.volume = std::move(grid.volume);
    CtSurface cs = surface_from_volume(std::move(read), run, t0);
    out.seconds.mask = cs.seconds_mask;
    for (const StageReport& r : cs.surface.stages)
      (r.stage == "iso_surface" ? out.seconds.surface : out.seconds.cleanup) += r.seconds;
    out.surface = std::move(cs.surface.mesh);
  } catch (const Error& e) {
    out.error_code = "extraction_failed";
    out.error =
        without_file_names(e.problem(), s.files) + (e.context().field.empty() ? "" : " (" + e.context().field + ")");
  } catch (const std::bad_alloc&) {
    out.error_code = "out_of_memory";
    out.error = "out of memory while extracting the surface";
  } catch (const std::exception& e) {
    out.error_code = "internal_error";
    out.error = e.what();
  }
  return out;
}

// Merges one extracted series (or records its failure); returns its log line.
std::string merge_one(const std::string& store, const PlannedStudy& p, Extracted& x, const Run& run, IngestRun& out) {
  const ScopedOmpThreads threads(run.settings.ingest.merge_threads);
  const PlannedSeries& s = p.series[static_cast<std::size_t>(p.chosen)];
  LedgerEntry e = row(p, s, true);
  e.attempts = 1;
  e.seconds = x.seconds;
  auto fail = [&](const std::string& code, const std::string& why) {
    e.state = LedgerState::Failed;
    e.reason_code = code;
    e.reason = why;
    record_ledger(store, {e});
    ++out.failed;
    ++out.failed_by_reason[code];
    return p.label + ": failed: " + why;
  };
  if (!x.error_code.empty()) return fail(x.error_code, x.error);
  AddRequest req;
  req.source = p.label;
  req.content_hash = x.content_hash;
  req.age_months = p.age_months;
  req.sex = p.sex;
  req.software_version = version();
  req.ledger = e;
  try {
    const AddResult r = add_to_store(store, x.surface, req, run.settings.atlas);
    e.seconds.registration = r.measures.registration_seconds;
    e.seconds.merge = r.measures.seconds - r.measures.registration_seconds;
    out.stage_seconds += e.seconds;
    ++out.added;
    ++out.added_by_bin[r.bin];
    return p.label + ": added to " + r.bin + " (member " + std::to_string(r.members) + ")";
  } catch (const QualityGateError& err) {
    return fail("registration_failed",
                err.problem());  // the quality gate: the study is recorded failed, with the figures
  } catch (const FaceCutError& err) {
    return fail("face_cut_failed", err.problem());
  } catch (const InputError& err) {
    if (err.problem().find("in the store already") == std::string::npos) return fail("merge_failed", err.problem());
    e.state = LedgerState::Skipped;
    e.reason_code = "already_in_store";
    e.reason = "the same scan is in the store already (added by another command or study)";
    record_ledger(store, {e});
    ++out.skipped;
    ++out.skipped_by_reason[e.reason_code];
    return p.label + ": skipped: " + e.reason;
  } catch (const ComputationError& err) {
    return fail("merge_failed", err.problem());
  }
}

}  // namespace cranio::ingest_detail
