// `cranio pacs find` and `cranio pacs ingest`: a PACS as the archive
// (docs/ingest.md, "PACS"); `cranio pacs store`: results into it
// (docs/dicom.md).
#include <cranio/ingest.h>

#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {
namespace {

void add_calling_ae(CLI::App* cmd, Context& context);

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

void add_calling_ae(CLI::App* cmd, Context& context) {
  add_setting<std::string>(cmd, context, "--calling-ae", "cranio's AE title ([pacs] calling_ae)",
                           [](Settings& s, const std::string& ae) { s.pacs.calling_ae = ae; });
}

void add_store(CLI::App& pacs, Context& context) {
  auto* cmd =
      pacs.add_subcommand("store", "Send the DICOM objects --dicom-out wrote to the PACS, and check them there");
  auto c = std::make_shared<PacsStoreCommand>();
  auto node = std::make_shared<std::string>();
  cmd->add_option("dir", c->dir, "The folder --dicom-out wrote")->required();
  cmd->add_option("--pacs", *node, "The PACS: HOST:PORT:AE")->required();
  cmd->add_option("--commit-port", c->commit_port,
                  "Ask for storage commitment; the PACS answers on this port (it must know cranio's AE there)")
      ->check(CLI::Range(1, 65535));
  add_calling_ae(cmd, context);
  cmd->callback([&context, c, node] {
    c->node = parse_pacs_node(*node);
    const PacsStoreRun r = run_pacs_store(*c, context.run());
    std::printf("pacs store %s -> %s\n  %s\n", c->dir.string().c_str(), node->c_str(),
                pacs_store_text(r.result).c_str());
    ResultsDicomRun summary;
    summary.stored = r.result;
    nlohmann::json j = summary;
    j["files"] = r.files;
    context.write_summary(j);
  });
}

}  // namespace

void add_dicom_out_options(CLI::App* cmd, Context& context, ResultsDicomRequest& d, std::string& pacs) {
  cmd->add_option("--dicom-out", d.out_dir,
                  "Also write the report (Encapsulated PDF) and the findings (TID 1500 SR) as DICOM objects in the "
                  "patient's study, into this folder (docs/dicom.md)");
  cmd->add_option("--study", d.study.accession_number,
                  "The study the results join, by accession number (C-FIND on --pacs), when scan a is no DICOM CT");
  cmd->add_option("--patient-id", d.study.patient_id, "The same by patient ID (the patient must have one study)");
  cmd->add_option("--pacs", pacs, "The PACS for --study, --patient-id and --store-to-pacs: HOST:PORT:AE");
  cmd->add_flag("--store-to-pacs", d.store, "Send the DICOM objects to --pacs and check that they arrived");
  cmd->add_option("--commit-port", d.commit_port, "With --store-to-pacs: ask for storage commitment, answered here")
      ->check(CLI::Range(1, 65535));
  add_calling_ae(cmd, context);
}

void finish_dicom_flags(ResultsDicomRequest& d, const std::string& pacs) {
  if (!pacs.empty()) d.pacs = parse_pacs_node(pacs);
}

void add_pacs_commands(CLI::App& app, Context& context) {
  auto* pacs = app.add_subcommand("pacs", "A PACS as the archive and as the results' destination: find, ingest, store");
  pacs->require_subcommand(1);
  add_find(*pacs, context);
  add_ingest(*pacs, context);
  add_store(*pacs, context);
}

}  // namespace cranio::app
