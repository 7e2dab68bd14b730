// run_ingest: the plan recorded in the ledger, then the chosen series'
// surfaces extracted on worker threads and merged in plan order on the
// calling thread. Merges are serialised and ordered, so 1 and N workers give
// identical atlases; each merge marks its ledger row in its own transaction,
// so a killed run resumes without losing or doubling anything.
#include <cranio/core.h>
#include <cranio/ingest.h>
#include <omp.h>

#include "ingest_internal.h"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <new>
#include <optional>
#include <thread>

namespace cranio {
namespace {

using namespace ingest_detail;

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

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
    init_store(rq.store, run.settings.atlas, false, run.settings.privacy);
    out.created_store = true;
  }
  if (!rq.dry_run) tidy_store(rq.store);  // what a killed run's last add left
  out.plan = plan_ingest(rq, run);
  const bool retry = run.settings.ingest.retry_failed;
  std::vector<const PlannedStudy*> todo;
  for (const PlannedStudy& p : out.plan.studies) {
    ++out.studies;
    const Todo t = classify(p, retry);
    if (t == Todo::Process)
      todo.push_back(&p);
    else
      tally(p, t, out);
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
