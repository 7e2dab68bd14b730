// `cranio ingest extract PLAN --study N -o SURFACE` and
// `cranio ingest merge PLAN --study N --surface SURFACE --store STORE`: one
// study of a dry run's plan per process, for workflows/Snakefile.
#include <cranio/ingest.h>

#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {
namespace {

nlohmann::json step_json(const IngestStepRun& r) {
  return {{"study", r.label}, {"outcome", r.outcome}, {"counts", ingest_run_json(r.counts)}};
}

}  // namespace

void add_ingest_steps(CLI::App& ingest, Context& context) {
  auto rq = std::make_shared<IngestStepRequest>();
  auto* extract = ingest.add_subcommand("extract", "Extract one study of a dry run's plan (a workflow step)");
  extract->add_option("plan", rq->plan, "--json of `ingest --dry-run --show-paths`")->required();
  extract->add_option("--study", rq->study, "The study's ordinal in the plan, from 1")->required();
  extract->add_option("-o,--output", rq->surface, "Surface to write (PLY); SURFACE.json is written beside it")
      ->required();
  extract->callback([&context, rq] {
    const IngestStepRun r = run_ingest_extract(*rq, context.run());
    std::printf("%s\n", r.line.c_str());
    context.write_summary(step_json(r));
  });
  auto* merge = ingest.add_subcommand("merge", "Merge one extracted study into its bin (a workflow step)");
  merge->add_option("plan", rq->plan, "--json of `ingest --dry-run --show-paths`")->required();
  merge->add_option("--study", rq->study, "The study's ordinal in the plan, from 1")->required();
  merge->add_option("--surface", rq->surface, "The surface `ingest extract` wrote")->required();
  merge->add_option("--store", rq->store, "Atlas store (must exist)")->required();
  merge->callback([&context, rq] {
    const IngestStepRun r = run_ingest_merge(*rq, context.run());
    std::printf("%s\n", r.line.c_str());
    context.write_summary(step_json(r));
  });
}

}  // namespace cranio::app
