// Registration of the subcommands; each lives in its own cmd_*.cpp and
// only parses flags, calls one pipeline function and prints its result.
#pragma once

#include <CLI/CLI.hpp>

#include <cranio/ingest.h>

#include "cli_support.h"

namespace cranio::app {

void add_mesh_commands(CLI::App& app, Context& context);
void add_mesh_tool_commands(CLI::App& mesh, Context& context);  // clean, fill-holes, ... (cmd_mesh_tools.cpp)
void add_demo_command(CLI::App& app, Context& context);
void add_register_command(CLI::App& app, Context& context);
void add_features_command(CLI::App& app, Context& context);
void add_compare_command(CLI::App& app, Context& context);
void add_follow_up_command(CLI::App& app, Context& context);
// The findings' sentences ("finding:" outside the normal range, else
// "measure:") and the report's path(s), for compare and follow-up (cmd_compare.cpp).
void print_findings_and_report(const std::vector<Finding>& findings, const std::string& out, bool pdf);
void add_surface_command(CLI::App& app, Context& context);
void add_phantom_command(CLI::App& app, Context& context);
void add_atlas_commands(CLI::App& app, Context& context);
void add_ingest_command(CLI::App& app, Context& context);               // ingest, ingest status
void add_phantom_archive_command(CLI::App& phantom, Context& context);  // cmd_ingest.cpp
void add_ingest_steps(CLI::App& ingest, Context& context);              // ingest extract, merge
void add_pacs_commands(CLI::App& app, Context& context);                // pacs find, pacs ingest, pacs store
// `pacs store` and --calling-ae (cmd_results_dicom.cpp).
void add_pacs_store_command(CLI::App& pacs, Context& context);
void add_calling_ae(CLI::App* command, Context& context);
// Ingest progress: one line rewritten at a terminal, finished studies on stdout (cmd_ingest.cpp).
IngestProgressSink ingest_progress_printer();
void add_atlas_inspect_commands(CLI::App& atlas, Context& context);  // list, check, show, export
// --dicom-out, --study, --patient-id, --pacs, --store-to-pacs, --commit-port
// (cmd_results_dicom.cpp); `pacs` receives --pacs's text, parsed by finish_dicom_flags.
void add_dicom_out_options(CLI::App* command, Context& context, ResultsDicomRequest& request, std::string& pacs);
void finish_dicom_flags(ResultsDicomRequest& request, const std::string& pacs);
// --outputs default|all ([compare.outputs] all), for compare and follow-up (cmd_compare.cpp).
void add_outputs_option(CLI::App* command, Context& context);
// CT flags shared by `surface`, `atlas add` and `compare` (cmd_surface.cpp).
void add_ct_options(CLI::App* command, Context& context);

}  // namespace cranio::app
