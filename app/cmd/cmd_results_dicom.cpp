// The results' DICOM flags of `compare` and `follow-up`, and `cranio pacs
// store` (docs/dicom.md).
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

void add_calling_ae(CLI::App* cmd, Context& context) {
  add_setting<std::string>(cmd, context, "--calling-ae", "cranio's AE title ([pacs] calling_ae)",
                           [](Settings& s, const std::string& ae) { s.pacs.calling_ae = ae; });
}

void add_pacs_store_command(CLI::App& pacs, Context& context) {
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
    context.write_summary(r);
  });
}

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

}  // namespace cranio::app
