// run_ingest: the plan recorded in the ledger, then the chosen series'
// surfaces extracted on worker threads and merged in plan order on the
// calling thread. Merges are serialised and ordered, so 1 and N workers give
// identical atlases; each merge marks its ledger row in its own transaction,
// so a killed run resumes without losing or doubling anything.
#include <cranio/core.h>
#include <cranio/ingest.h>
#include <omp.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <new>
#include <optional>
#include <thread>

namespace cranio {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

enum class Todo { Process, AlreadyDone, Skipped, Failed };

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

struct Extracted {
  Mesh surface;
  std::string content_hash;
  StageSeconds seconds;
  std::string error_code, error;  // non-empty: failed
};

// Readers name the slice files they blame; archive file names may be UIDs
// or patient names, so the ledger says "file #k" (k: the file's place in
// the series sorted by path) instead.
std::string without_file_names(std::string message, const std::vector<std::string>& files) {
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string name = fs::path(files[k]).filename().string();
    if (name.size() < 3) continue;
    for (std::size_t at = message.find(name); at != std::string::npos; at = message.find(name, at))
      message.replace(at, name.size(), "file #" + std::to_string(k + 1));
  }
  return message;
}

// One chosen series to a surface; every failure becomes a reason, so that
// nothing escapes the worker thread.
Extracted extract(const PlannedSeries& s, const std::string& label, const Run& run) {
  Extracted out;
  try {
    const auto t0 = Clock::now();
    VolumeRead read = read_dicom_series(s.files, label, run.settings.dicom);
    out.seconds.read = read.seconds;
    out.content_hash = scan_content_hash("", &read);
    CtSurface cs = surface_from_volume(std::move(read), label, run, t0);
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

// The ordered queue between the workers and the merging thread.
class ExtractionQueue {
 public:
  ExtractionQueue(std::size_t n, std::size_t window) : slots_(n), window_(window) {}

  // Worker side: the next index to extract, or nullopt when done.
  std::optional<std::size_t> take() {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return next_ >= slots_.size() || next_ < merged_ + window_; });
    if (next_ >= slots_.size()) return std::nullopt;
    return next_++;
  }
  void put(std::size_t i, Extracted e) {
    {
      std::lock_guard lock(m_);
      slots_[i] = std::move(e);
    }
    cv_.notify_all();
  }
  // Merging side: waits up to `tick` for slot i.
  std::optional<Extracted> get(std::size_t i, std::chrono::milliseconds tick) {
    std::unique_lock lock(m_);
    if (!cv_.wait_for(lock, tick, [&] { return slots_[i].has_value(); })) return std::nullopt;
    Extracted e = std::move(*slots_[i]);
    slots_[i].reset();
    return e;
  }
  // No more work is handed out; workers finish their current series.
  void cancel() {
    {
      std::lock_guard lock(m_);
      next_ = slots_.size();
    }
    cv_.notify_all();
  }
  void merged_one() {
    {
      std::lock_guard lock(m_);
      ++merged_;
    }
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<std::optional<Extracted>> slots_;
  std::size_t window_, next_ = 0, merged_ = 0;
};

// Merges one extracted series (or records its failure); returns its log line.
std::string merge_one(const std::string& store, const PlannedStudy& p, Extracted& x, const Run& run, IngestRun& out) {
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

void process(const std::string& store, const std::vector<const PlannedStudy*>& todo, const Run& run,
             const IngestProgressSink& progress, IngestRun& out) {
  const IngestOptions& o = run.settings.ingest;
  const int workers = std::max(1, o.workers);
  ExtractionQueue queue(todo.size(), static_cast<std::size_t>(workers * std::max(1, o.lookahead)));
  Run quiet = run;  // workers report through the ledger, not the sinks (which are not thread-safe)
  quiet.progress = {};
  quiet.output = {};
  // Each worker gets its share of the cores for the stages' OpenMP loops.
  const int threads_each = std::max(1, omp_get_max_threads() / workers);
  // If a merge throws (a damaged catalog, a full disk), the workers are
  // stopped and joined before the error leaves this function.
  struct Pool {
    ExtractionQueue& queue;
    std::vector<std::thread> threads;
    ~Pool() {
      queue.cancel();
      for (std::thread& t : threads) t.join();
    }
  } pool{queue, {}};
  for (int w = 0; w < workers; ++w)
    pool.threads.emplace_back([&] {
      omp_set_num_threads(threads_each);
      while (const std::optional<std::size_t> i = queue.take()) {
        const PlannedStudy& p = *todo[*i];
        queue.put(*i, extract(p.series[static_cast<std::size_t>(p.chosen)], p.label, quiet));
      }
    });
  const auto t0 = Clock::now();
  IngestProgress pr;
  pr.total = static_cast<int>(todo.size());
  auto report = [&](const std::string& stage, const std::string& line) {
    pr.stage = stage;
    pr.line = line;
    pr.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (progress) progress(pr);
  };
  for (std::size_t i = 0; i < todo.size(); ++i) {
    pr.current = todo[i]->label;
    std::optional<Extracted> x;
    while (!(x = queue.get(i, std::chrono::milliseconds(500)))) report("extracting", "");
    report("merging", "");
    const std::string line = merge_one(store, *todo[i], *x, run, out);
    queue.merged_one();
    ++pr.done;
    report("done", line);
  }
}

}  // namespace

IngestRun run_ingest(const IngestRequest& rq, const Run& run, const IngestProgressSink& progress) {
  const auto t0 = Clock::now();
  IngestRun out;
  std::error_code ec;
  if (!rq.dry_run && !fs::exists(fs::path(rq.store) / "catalog.sqlite", ec)) {
    init_store(rq.store, run.settings.atlas);
    out.created_store = true;
  }
  out.plan = plan_ingest(rq, run);
  const bool retry = run.settings.ingest.retry_failed;
  std::vector<const PlannedStudy*> todo;
  for (const PlannedStudy& p : out.plan.studies) {
    ++out.studies;
    switch (classify(p, retry)) {
      case Todo::Process:
        todo.push_back(&p);
        break;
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
    }
  }
  out.pending = static_cast<int>(todo.size());
  if (!rq.dry_run) {
    record_ledger(rq.store, plan_rows(out.plan, retry));
    process(rq.store, todo, run, progress, out);
    out.pending = 0;
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  out.peak_rss_mib = peak_rss_mib();
  return out;
}

}  // namespace cranio
