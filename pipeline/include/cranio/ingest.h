// Archive ingest (`cranio ingest`, docs/ingest.md): every study under some
// folders or DICOMDIRs, one series chosen per study, its surface extracted
// and merged into its age/sex bin, with a ledger in the store's catalog.
//
// Nothing that identifies a patient or a study leaves this stage: studies
// and series are named by keyed hashes (ledger_key) and by their ordinal
// in the plan; UIDs, names, dates of birth, descriptions and paths stay in
// memory (unreadable files are listed by path only in IngestPlan, for
// `--show-paths`).
#pragma once

#include <cranio/pacs.h>
#include <cranio/pipeline.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace cranio {

struct IngestRequest {
  std::vector<std::string> roots;  // folders and DICOMDIR files
  std::string store;               // created when missing
  bool dry_run = false;            // plan only: nothing is written
};

// One series of a study in the plan.
struct PlannedSeries {
  std::string key;  // ledger key (keyed hash of the sorted SOPInstanceUIDs)
  int series_number = 0;
  std::string modality;
  int slices = 0;
  double slice_spacing_mm = 0.0;  // NaN when unknown
  SeriesVerdict verdict;
  std::vector<std::string> files;  // in memory only
};

struct PlannedStudy {
  std::string key;    // ledger key of the StudyInstanceUID
  std::string label;  // "study 3 of 20 (k1a2b3c4)": ordinal and key prefix, for messages
  std::vector<PlannedSeries> series;
  int chosen = -1;                  // index into series; -1: none eligible
  std::string bin;                  // empty: no bin (reason below)
  std::string reason_code, reason;  // why the study is skipped, when it is
  double age_months = 0.0;
  std::string sex;
  std::string study_date;                       // ordering only
  std::string order_key;                        // ordering only: unkeyed hash of the StudyInstanceUID
  LedgerState previous = LedgerState::Pending;  // the chosen series' ledger state before this run
  bool in_ledger = false;                       // it has a ledger row already
};

struct IngestPlan {
  std::vector<PlannedStudy> studies;  // in merge order: study date, then order_key (the same for any store)
  std::vector<UnreadableFile> unreadable;
  int files_scanned = 0, non_dicom_files = 0, dicomdirs = 0;
  PseudonymKey key;  // the store's key (plan_only_key() for a dry run without a store)
};

// The ledger keys: the folder and the PACS ingest must make them alike, so
// that a study retrieved from a PACS is known as the same study on disk.
std::string study_ledger_key(const PseudonymKey& key, const std::string& study_uid);
std::string series_ledger_key(const PseudonymKey& key, const std::vector<std::string>& sorted_sop_instance_uids);

// Indexes the roots and chooses each study's series and bin; reads the
// store's ledger (if the store exists) but writes nothing.
IngestPlan plan_ingest(const IngestRequest& request, const Run& run);

// Progress, reported from the calling thread only (libraries never print).
struct IngestProgress {
  int done = 0, total = 0;  // chosen series to process in this run
  double seconds = 0.0;     // since the processing began
  std::string current;      // the study being merged or waited for ("study 3 of 20 (...)")
  std::string stage;        // "extracting", "merging", "added", "failed", "skipped"
  std::string line;         // a finished study's log line, or empty
};
using IngestProgressSink = std::function<void(const IngestProgress&)>;

struct IngestRun {
  IngestPlan plan;
  int studies = 0, added = 0, skipped = 0, failed = 0, already_done = 0;
  int pending = 0;  // a dry run: studies it would process
  std::map<std::string, int> added_by_bin;
  std::map<std::string, int> skipped_by_reason;  // reason code -> studies
  std::map<std::string, int> failed_by_reason;
  bool created_store = false;
  double seconds = 0.0;
  StageSeconds stage_seconds;  // summed over the series processed
  double peak_rss_mib = 0.0;
};

// Plans, records the plan in the ledger (pending rows), then extracts the
// chosen series' surfaces on [ingest] workers threads and merges them in
// plan order, each merge marking its ledger row in the same transaction.
// Killed at any moment and run again, it loses nothing and adds nothing
// twice. A series that fails gets a ledger row with the reason; the run
// goes on. With dry_run, returns the plan with the counts it would give.
IngestRun run_ingest(const IngestRequest& request, const Run& run, const IngestProgressSink& progress = {});

// ---------------------------------------------------------------------------
// The workflow's steps (workflows/Snakefile, docs/scale-out.md): one study
// of a dry run's plan extracted, or merged, by a process of its own, giving
// the surfaces, ledger rows and atlas revisions run_ingest gives.

// The dry run's plan as JSON ("plan" in `--json` of `ingest --dry-run`), in
// merge order: each study's ordinal, bin, what a run would do with it
// ("todo": process, already_done, skipped, failed) and its series. With
// show_paths it also holds the roots and each series' files (identifying:
// the workflow asks for them, and keeps the plan in its work folder).
nlohmann::json ingest_plan_json(const IngestRun& run, const IngestRequest& request, bool show_paths);

struct IngestStepRequest {
  std::string plan;     // the `--json` summary of `cranio ingest --dry-run --show-paths`
  int study = 0;        // the study's ordinal in the plan, from 1
  std::string surface;  // extract: written (with SURFACE.json beside it); merge: read
  std::string store;    // merge: the atlas store, which must exist
};

struct IngestStepRun {
  std::string label;    // "study 3 of 20 (k1a2b3c4)"
  std::string outcome;  // extract: extracted, failed; merge: added, failed, skipped, already_done
  std::string line;     // the log line
  IngestRun counts;     // merge: this study's counts
};

// Extracts the study's chosen series to `surface` (PLY, LPS, mm) and writes
// SURFACE.json (content hash, stage seconds, or the failure's reason). A
// failed extraction is an outcome, not an error, so that its bin's chain of
// merges goes on and the merge records it in the ledger.
IngestStepRun run_ingest_extract(const IngestStepRequest& request, const Run& run);

// Merges an extracted study into its bin (or records its failure), with its
// ledger rows, as run_ingest's merge does. Merges of one bin must run in plan
// order; merges of different bins may run at once.
IngestStepRun run_ingest_merge(const IngestStepRequest& request, const Run& run);

// `cranio ingest status STORE`: the ledger grouped by study.
struct IngestStatus {
  int studies = 0, series = 0;
  std::map<std::string, int> studies_by_state;   // state of each study's chosen series, or "skipped"
  std::map<std::string, int> skipped_by_reason;  // studies
  std::map<std::string, int> failed_by_reason;
  std::map<std::string, int> added_by_bin;
  StageSeconds stage_seconds;  // summed over added series
  std::vector<LedgerEntry> entries;
};
IngestStatus ingest_status(const std::string& store);

// Text forms: the dry run's plan (what is taken, and why each other series
// is not), the end-of-run summary table, the ledger report, and the one
// progress line ("3/20 studies, 2.1/min, ETA 8 min: study 4 of 20 (...): extracting").
// `show_paths` adds the unreadable files' paths (identifying: off by default).
std::string ingest_plan_text(const IngestRun& run, bool show_paths);
std::string ingest_summary_text(const IngestRun& run, bool show_paths);
std::string ingest_status_text(const IngestStatus& status);
std::string ingest_progress_text(const IngestProgress& progress);

nlohmann::json ingest_run_json(const IngestRun& run);  // the --json summary
nlohmann::json ingest_status_json(const IngestStatus& status);
nlohmann::json stage_seconds_json(const StageSeconds& seconds);

// ---------------------------------------------------------------------------
// PACS (`cranio pacs find`, `cranio pacs ingest`; settings [pacs])

struct PacsRequest {
  PacsNode node;
  PacsQuery query;
};

struct PacsFindRun {
  std::vector<PacsStudy> studies;  // UIDs in memory only; printed with show_identifiers
};
PacsFindRun run_pacs_find(const PacsRequest& request, const Run& run);
// One line per study (ordinal, age, sex, series) and per series (number,
// modality, instances); UIDs only with show_identifiers.
std::string pacs_find_text(const PacsFindRun& run, bool show_identifiers);
nlohmann::json pacs_find_json(const PacsFindRun& run, bool show_identifiers);

struct PacsIngestRequest {
  PacsRequest pacs;
  std::string store;
  RetrieveMethod method = RetrieveMethod::Get;
  int move_port = 0;    // C-MOVE: cranio's storage SCP port
  std::string move_ae;  // C-MOVE destination; empty: [pacs] calling_ae
};

struct PacsIngestRun {
  IngestRun ingest;          // totals over the batches
  int retrieved_series = 0;  // series retrieved whole (the chosen ones)
  int sampled_series = 0;    // series judged from one retrieved instance
  double retrieve_seconds = 0.0;
  // Refused by the retrievals: instances not asked for (another study,
  // series or instance), and C-MOVE associations from another AE or peer.
  int refused_instances = 0, refused_associations = 0;
};

// Finds the studies; for each one not finished in the ledger, judges its
// CT series from one retrieved instance each, retrieves the one to take
// into STORE/spool, and ingests the batch as `cranio ingest` does; the
// batch's spool is removed after. A study whose retrieval fails after the
// retries gets a failed ledger row (retrieve_failed) and the run goes on.
PacsIngestRun run_pacs_ingest(const PacsIngestRequest& request, const Run& run,
                              const IngestProgressSink& progress = {});
std::string pacs_ingest_text(const PacsIngestRun& run);
nlohmann::json pacs_ingest_json(const PacsIngestRun& run);

// Adds a part's counts to a total (batches of one run).
void accumulate(IngestRun& total, const IngestRun& part);

// `cranio phantom archive -o DIR`: settings from [synth.archive] and
// [synth.ct]. DIR/truth.json names each study's folder, its age, sex,
// bin and the series folder ingest must take (or why none).
struct ArchivePhantomRun {
  int studies = 0, files = 0;
  nlohmann::json truth;
};
ArchivePhantomRun run_phantom_archive(const std::filesystem::path& output, const Run& run);

}  // namespace cranio
