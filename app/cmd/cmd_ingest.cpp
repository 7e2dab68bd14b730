// `cranio ingest ROOT... --store STORE`, `cranio ingest status STORE` and
// `cranio phantom archive -o DIR`: archives into the atlas (docs/ingest.md).
#include <unistd.h>

#include <cranio/ingest.h>

#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {
namespace {

void add_status(CLI::App& ingest, Context& context) {
  auto* cmd = ingest.add_subcommand("status", "Report the ingest ledger of a store");
  auto store = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("store", *store, "Atlas store")->required();
  cmd->add_flag("--json", *json, "Print the ledger as JSON instead of the table");
  cmd->callback([&context, store, json] {
    const IngestStatus st = ingest_status(*store);
    const nlohmann::json j = ingest_status_json(st);
    if (*json)
      std::printf("%s\n", j.dump(2).c_str());
    else
      std::printf("%s", ingest_status_text(st).c_str());
    context.write_summary(j);
  });
}

}  // namespace

// At a terminal one progress line, rewritten in place; finished studies as
// log lines on stdout everywhere.
IngestProgressSink ingest_progress_printer() {
  const bool terminal = isatty(STDERR_FILENO) == 1;
  return [terminal](const IngestProgress& p) {
    if (terminal) std::fprintf(stderr, "\r\033[K");
    if (!p.line.empty()) {
      std::printf("%s\n", p.line.c_str());
      std::fflush(stdout);
    }
    if (terminal && p.done < p.total) std::fprintf(stderr, "%s", ingest_progress_text(p).c_str());
    if (terminal) std::fflush(stderr);
  };
}

void add_ingest_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("ingest", "Add every eligible head CT of archive folders or DICOMDIRs to the atlas");
  struct Args {
    IngestRequest request;
    bool show_paths = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("roots", a->request.roots, "Archive folders (searched recursively) or DICOMDIR files");
  cmd->add_option("--store", a->request.store, "Atlas store (created when missing)");
  add_setting<int>(cmd, context, "--workers", "Surface extractions in parallel ([ingest] workers)",
                   [](Settings& s, const int& workers) { s.ingest.workers = workers; })
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--dry-run", a->request.dry_run, "Print what would be taken, and why each other series is not");
  add_setting_flag(cmd, context, "--retry-failed", "Process series that failed in an earlier run again",
                   [](Settings& s) { s.ingest.retry_failed = true; });
  cmd->add_flag(
      "--show-paths", a->show_paths,
      "List unreadable files, and in a dry run's --json each series' files, by path (paths may identify patients)");
  add_status(*cmd, context);
  add_ingest_steps(*cmd, context);
  cmd->callback([&context, cmd, a] {
    if (!cmd->get_subcommands().empty()) return;  // status, extract, merge
    if (a->request.roots.empty() || a->request.store.empty())
      throw CLI::ValidationError("ingest", "give archive folders and --store STORE (or: cranio ingest status STORE)");
    const IngestRun r = run_ingest(a->request, context.run(), ingest_progress_printer());
    if (a->request.dry_run)
      std::printf("%s", ingest_plan_text(r, a->show_paths).c_str());
    else
      std::printf("%s", ingest_summary_text(r, a->show_paths).c_str());
    nlohmann::json j = ingest_run_json(r);
    if (a->request.dry_run) j["plan"] = ingest_plan_json(r, a->request, a->show_paths);
    context.write_summary(j);
    if (r.failed > 0 && !a->request.dry_run) context.set_exit_code(5);
  });
}

void add_phantom_archive_command(CLI::App& phantom, Context& context) {
  auto* cmd = phantom.add_subcommand("archive", "Write a PACS-like CT archive with the expected choices in truth.json");
  auto output = std::make_shared<std::string>();
  cmd->add_option("-o,--output", *output, "Folder to create (must not exist)")->required();
  add_setting<int>(cmd, context, "--studies", "Number of studies ([synth.archive] studies)",
                   [](Settings& s, const int& n) { s.archive.studies = n; })
      ->check(CLI::Range(1, 9999));
  add_setting<int>(cmd, context, "--seed", "Seed of ages, sexes, UIDs and noise ([synth.archive] seed)",
                   [](Settings& s, const int& seed) { s.archive.seed = seed; })
      ->check(CLI::NonNegativeNumber);
  add_setting_flag(cmd, context, "--dicomdir", "Also write a DICOMDIR at the top",
                   [](Settings& s) { s.archive.dicomdir = true; });
  cmd->callback([&context, output] {
    const ArchivePhantomRun r = run_phantom_archive(*output, context.run());
    std::printf("archive: %d studies, %d DICOM files -> %s\n", r.studies, r.files, output->c_str());
    context.write_summary({{"studies", r.studies}, {"files", r.files}, {"output", *output}});
  });
}

}  // namespace cranio::app
