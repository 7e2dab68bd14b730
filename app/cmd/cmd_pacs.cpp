// `cranio pacs find` and `cranio pacs ingest`: a PACS as the archive
// (docs/ingest.md, "PACS"); `pacs store` is in cmd_results_dicom.cpp.
#include <cranio/ingest.h>

#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {
namespace {

struct NodeArgs {
  PacsRequest request;
  double age_from = std::numeric_limits<double>::quiet_NaN(), age_to = std::numeric_limits<double>::quiet_NaN();
};

void add_node_flags(CLI::App& cmd, Context& context, NodeArgs& a) {
  cmd.add_option("--host", a.request.node.host, "PACS host name or address")->required();
  cmd.add_option("--port", a.request.node.port, "PACS DICOM port")->required()->check(CLI::Range(1, 65535));
  cmd.add_option("--called-ae", a.request.node.called_ae, "The PACS's AE title")->required();
  add_calling_ae(&cmd, context);
  cmd.add_option("--modality", a.request.query.modality, "Studies holding this modality")->capture_default_str();
  cmd.add_option("--study-date", a.request.query.study_date, "DICOM date or range, e.g. 20250101-20251231");
  cmd.add_option("--age-from", a.age_from, "Youngest age, months");
  cmd.add_option("--age-to", a.age_to, "Oldest age, months");
}

void apply(NodeArgs& a) {
  a.request.query.age_from_months = a.age_from;
  a.request.query.age_to_months = a.age_to;
}

void add_find(CLI::App& pacs, Context& context) {
  auto* cmd = pacs.add_subcommand("find", "C-FIND studies and their series");
  auto a = std::make_shared<NodeArgs>();
  auto ids = std::make_shared<bool>(false);
  add_node_flags(*cmd, context, *a);
  cmd->add_flag("--show-identifiers", *ids, "Also print study dates and UIDs (they identify studies)");
  cmd->callback([&context, a, ids] {
    apply(*a);
    const PacsFindRun r = run_pacs_find(a->request, context.run());
    std::printf("%s", pacs_find_text(r, *ids).c_str());
    context.write_summary(pacs_find_json(r, *ids));
  });
}

void add_ingest(CLI::App& pacs, Context& context) {
  auto* cmd = pacs.add_subcommand("ingest", "Retrieve the eligible head CTs into the store's spool and ingest them");
  auto a = std::make_shared<NodeArgs>();
  auto rq = std::make_shared<PacsIngestRequest>();
  auto method = std::make_shared<std::string>("get");
  add_node_flags(*cmd, context, *a);
  cmd->add_option("--store", rq->store, "Atlas store (created when missing)")->required();
  cmd->add_option("--retrieve", *method, "get (C-GET) or move (C-MOVE to cranio's storage SCP)")
      ->check(CLI::IsMember({"get", "move"}))
      ->capture_default_str();
  cmd->add_option("--move-port", rq->move_port, "C-MOVE: the port cranio listens on")->check(CLI::Range(1, 65535));
  cmd->add_option("--move-ae", rq->move_ae, "C-MOVE: the destination AE title the PACS knows (default: calling AE)");
  add_setting<int>(cmd, context, "--workers", "Surface extractions in parallel ([ingest] workers)",
                   [](Settings& s, const int& workers) { s.ingest.workers = workers; })
      ->check(CLI::Range(1, 256));
  add_setting_flag(cmd, context, "--retry-failed", "Retrieve and process studies that failed earlier again",
                   [](Settings& s) { s.ingest.retry_failed = true; });
  cmd->callback([&context, a, rq, method] {
    apply(*a);
    rq->pacs = a->request;
    rq->method = *method == "move" ? RetrieveMethod::Move : RetrieveMethod::Get;
    const PacsIngestRun r = run_pacs_ingest(*rq, context.run(), ingest_progress_printer());
    std::printf("%s", pacs_ingest_text(r).c_str());
    context.write_summary(pacs_ingest_json(r));
    if (r.ingest.failed > 0) context.set_exit_code(5);
  });
}

}  // namespace

void add_pacs_commands(CLI::App& app, Context& context) {
  auto* pacs = app.add_subcommand("pacs", "A PACS as the archive and as the results' destination: find, ingest, store");
  pacs->require_subcommand(1);
  add_find(*pacs, context);
  add_ingest(*pacs, context);
  add_pacs_store_command(*pacs, context);
}

}  // namespace cranio::app
