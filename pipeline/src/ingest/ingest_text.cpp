// Text forms of an ingest plan, run, ledger and progress. Studies are named
// by ordinal and key prefix, series by number: never by UID, description,
// kernel name or path (unless show_paths asks for the unreadable files).
#include <cranio/ingest.h>

#include <cmath>
#include <sstream>

namespace cranio {
namespace {

std::string series_line(const PlannedSeries& s) {
  std::ostringstream o;
  o.precision(3);
  o << "series " << s.series_number << " (" << s.modality;
  if (s.slices > 0) o << ", " << s.slices << (s.slices == 1 ? " slice" : " slices");
  if (!std::isnan(s.slice_spacing_mm)) o << ", " << s.slice_spacing_mm << " mm";
  if (s.slices > 0) o << ", " << s.verdict.kernel_class << " kernel";
  o << ")";
  return o.str();
}

std::string study_outcome(const PlannedStudy& p) {
  if (p.chosen < 0 || p.bin.empty()) return "skipped: " + p.reason;
  switch (p.previous) {
    case LedgerState::Added:
      return "already added to " + p.bin;
    case LedgerState::Skipped:
      return "skipped earlier: " + p.reason;
    case LedgerState::Failed:
      return "failed earlier: " + p.reason + " (--retry-failed tries again)";
    case LedgerState::Pending:
      break;
  }
  return "take -> " + p.bin;
}

void table(std::ostringstream& o, const char* title, const std::map<std::string, int>& rows) {
  if (rows.empty()) return;
  o << title << ":\n";
  for (const auto& [k, n] : rows) o << "  " << k << std::string(k.size() < 24 ? 24 - k.size() : 1, ' ') << n << "\n";
}

void unreadable(std::ostringstream& o, const IngestPlan& plan, bool show_paths) {
  if (plan.unreadable.empty()) return;
  o << "unreadable files: " << plan.unreadable.size() << (show_paths ? "" : " (--show-paths lists them)") << "\n";
  if (show_paths)
    for (const UnreadableFile& f : plan.unreadable) o << "  " << f.path << ": " << f.reason << "\n";
}

}  // namespace

std::string ingest_plan_text(const IngestRun& run, bool show_paths) {
  std::ostringstream o;
  o << "dry run: " << run.plan.files_scanned << " files, " << run.studies << " studies; nothing is written\n";
  for (const PlannedStudy& p : run.plan.studies) {
    o << p.label << ": " << study_outcome(p) << "\n";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const PlannedSeries& s = p.series[i];
      if (static_cast<int>(i) == p.chosen)
        o << "  take " << series_line(s) << "\n";
      else
        o << "  not " << series_line(s) << ": " << s.verdict.reason << "\n";
    }
  }
  o << "would process " << run.pending << ", already done " << run.already_done << ", skip " << run.skipped
    << ", failed earlier " << run.failed << "\n";
  unreadable(o, run.plan, show_paths);
  return o.str();
}

std::string ingest_summary_text(const IngestRun& run, bool show_paths) {
  std::ostringstream o;
  o << "studies " << run.studies << ": added " << run.added << ", already done " << run.already_done << ", skipped "
    << run.skipped << ", failed " << run.failed << " (" << std::lround(run.seconds) << " s)\n";
  table(o, "added per bin", run.added_by_bin);
  table(o, "skipped by reason", run.skipped_by_reason);
  table(o, "failed by reason", run.failed_by_reason);
  unreadable(o, run.plan, show_paths);
  return o.str();
}

std::string ingest_status_text(const IngestStatus& st) {
  std::ostringstream o;
  o << "ledger: " << st.studies << " studies, " << st.series << " series\n";
  table(o, "studies by state", st.studies_by_state);
  table(o, "added per bin", st.added_by_bin);
  table(o, "skipped by reason", st.skipped_by_reason);
  table(o, "failed by reason", st.failed_by_reason);
  for (const LedgerEntry& e : st.entries)
    if (e.chosen && e.state == LedgerState::Failed)
      o << "failed " << e.study_key.substr(0, 8) << ": " << e.reason << "\n";
  return o.str();
}

std::string ingest_progress_text(const IngestProgress& p) {
  std::ostringstream o;
  o.precision(2);
  o << p.done << "/" << p.total << " studies";
  if (p.done > 0 && p.seconds > 0.0) {
    const double per_min = 60.0 * p.done / p.seconds;
    o << ", " << std::fixed << per_min << "/min, ETA " << std::lround((p.total - p.done) / std::max(per_min, 1e-9))
      << " min";
  }
  if (!p.current.empty() && p.done < p.total && p.stage != "done") o << ": " << p.current << ": " << p.stage;
  return o.str();
}

}  // namespace cranio
