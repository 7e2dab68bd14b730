// `cranio atlas list|check|show|report|export`: inspecting the atlas store.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

void add_atlas_inspect_commands(CLI::App& atlas, Context& context) {
  auto store = std::make_shared<std::string>();
  auto* list = atlas.add_subcommand("list", "Bins with member counts, last update and convergence");
  list->add_option("store", *store, "Atlas store")->required();
  list->callback([&context, store] {
    const AtlasListRun r = run_atlas_list(*store, context.run());
    std::printf("%s", atlas_list_text(r).c_str());
    context.write_summary(r);
  });

  auto* check = atlas.add_subcommand("check", "Integrity check: exit 0 when consistent, 3 when not");
  check->add_option("store", *store, "Atlas store")->required();
  check->callback([&context, store] {
    const AtlasCheckRun r = run_atlas_check(*store, context.run());
    std::printf("%s", atlas_check_text(r).c_str());
    context.write_summary(r);
    require_consistent(r);
  });

  auto bin = std::make_shared<std::string>();
  auto* show = atlas.add_subcommand("show", "A bin's convergence table (thesis Table 4.1)");
  show->add_option("store", *store, "Atlas store")->required();
  show->add_option("--bin", *bin, "Bin name, e.g. F_3-6m")->required();
  show->callback([&context, store, bin] {
    const AtlasShowRun r = run_atlas_show(*store, *bin, context.run());
    std::printf("%s", atlas_show_text(r).c_str());
    context.write_summary(r);
  });

  auto report = std::make_shared<AtlasReportRequest>();
  auto report_dir = std::make_shared<std::string>();
  auto* rep =
      atlas.add_subcommand("report", "Self-contained HTML page per bin: members, mean and spread in 3D, convergence");
  rep->add_option("store", report->store, "Atlas store")->required();
  rep->add_option("--bin", report->bin, "One bin, e.g. F_3-6m (default: every bin with members)");
  rep->add_option("-o,--out", *report_dir, "Output folder (created if missing)")->required();
  rep->add_flag("--pdf", report->pdf, "Also write each page as PDF (A4, headless Chromium; [report.chromium])");
  rep->callback([&context, report, report_dir] {
    report->out_dir = *report_dir;
    const AtlasReportRun r = run_atlas_report(*report, context.run());
    for (const auto& p : r.pages) std::printf("%s\n", p.string().c_str());
    context.write_summary(r);
  });

  auto exp = std::make_shared<AtlasExportRequest>();
  auto* export_cmd = atlas.add_subcommand("export", "Write a bin's atlas (mean, std, count arrays)");
  export_cmd->add_option("store", exp->store, "Atlas store")->required();
  export_cmd->add_option("--bin", exp->bin, "Bin name")->required();
  export_cmd->add_option("-o,--output", exp->output, "Mesh file (.vtp keeps the arrays)")->required();
  export_cmd->callback([&context, exp] {
    const AtlasExportRun r = run_atlas_export(*exp, context.run());
    std::printf("%s", atlas_export_text(r).c_str());
    context.write_summary(r);
  });
}

}  // namespace cranio::app
