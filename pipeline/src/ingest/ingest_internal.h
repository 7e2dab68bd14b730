// Ingest's per-study steps, shared by run_ingest (ingest_run.cpp) and the
// workflow's separate extract and merge commands (ingest_steps.cpp).
#pragma once

#include <cranio/ingest.h>

#include <string>
#include <vector>

namespace cranio::ingest_detail {

// What a run does with a planned study, from its ledger state.
enum class Todo { Process, AlreadyDone, Skipped, Failed };
Todo classify(const PlannedStudy& p, bool retry_failed);
// Counts a study that is not processed (done, skipped or failed before).
void tally(const PlannedStudy& p, Todo t, IngestRun& out);

// The ledger row of one series of a study (chosen or not).
LedgerEntry row(const PlannedStudy& p, const PlannedSeries& s, bool chosen);

// The rows a run writes before processing: every series of every study not
// finished in an earlier run (finished rows are left as they are).
std::vector<LedgerEntry> plan_rows(const IngestPlan& plan, bool retry_failed);

struct Extracted {
  Mesh surface;              // patient LPS, mm
  std::string content_hash;  // of the series' files in slice order
  StageSeconds seconds;
  std::string error_code, error;  // non-empty: failed (no file names in it)
};

// One chosen series to a surface; never throws for a bad series.
Extracted extract(const PlannedSeries& s, const std::string& label, const Run& run);

// Merges one extracted series into its bin, or records its failure; counts
// it in `out` and returns its log line.
std::string merge_one(const std::string& store, const PlannedStudy& p, Extracted& x, const Run& run, IngestRun& out);

}  // namespace cranio::ingest_detail
