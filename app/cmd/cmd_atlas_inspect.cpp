// `cranio atlas list|check|show|export`: inspecting the atlas store.
#include <cranio/core.h>

#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {
namespace {

void print_convergence(const BinSummary& b) {
  std::printf("bin %s: %d members, revision %d, updated %s, spread %s\n", b.name.c_str(), b.members, b.revision,
              b.updated.c_str(), b.statistic.c_str());
  std::printf("%6s %12s %12s %14s %14s %8s %5s\n", "member", "coordinate", "normal", "mean_curv", "gauss_curv",
              "rms_mm", "conv");
  for (const MergeMeasures& m : b.convergence) {
    if (m.members == 1) {
      std::printf("%6d %12s %12s %14s %14s %8s %5s\n", 1, "template", "-", "-", "-", "-", "-");
      continue;
    }
    std::printf("%6d %12.5f %12.5f %14.4e %14.4e %8.3f %5s\n", m.members, m.d_coordinate, m.d_normal, m.d_mean,
                m.d_gaussian, m.registration_rms, m.registration_converged ? "yes" : "no");
  }
}

}  // namespace

void add_atlas_inspect_commands(CLI::App& atlas, Context& context) {
  auto store = std::make_shared<std::string>();
  auto* list = atlas.add_subcommand("list", "Bins with member counts, last update and convergence");
  list->add_option("store", *store, "Atlas store")->required();
  list->callback([&context, store] {
    nlohmann::json j = {{"bins", nlohmann::json::array()}};
    std::printf("%-10s %8s %9s %-21s %14s\n", "bin", "members", "revision", "updated", "last_change_mm");
    for (const BinSummary& b : list_store(*store)) {
      const double last = b.convergence.empty() ? 0.0 : b.convergence.back().d_coordinate;
      std::printf("%-10s %8d %9d %-21s %14.5f\n", b.name.c_str(), b.members, b.revision, b.updated.c_str(), last);
      nlohmann::json conv = nlohmann::json::array();
      for (const MergeMeasures& m : b.convergence) conv.push_back(merge_measures_json(m));
      j["bins"].push_back({{"bin", b.name},
                           {"members", b.members},
                           {"revision", b.revision},
                           {"updated", b.updated},
                           {"statistic", b.statistic},
                           {"convergence", conv}});
    }
    context.write_summary(j);
  });

  auto* check = atlas.add_subcommand("check", "Integrity check: exit 0 when consistent, 3 when not");
  check->add_option("store", *store, "Atlas store")->required();
  check->callback([&context, store] {
    const CheckReport r = check_store(*store);
    for (const std::string& p : r.problems) std::printf("problem: %s\n", p.c_str());
    context.write_summary({{"consistent", r.consistent}, {"problems", r.problems}, {"orphan_files", r.orphan_files}});
    if (!r.consistent)
      throw InputError("the store is inconsistent: " + r.problems.front() +
                           (r.problems.size() > 1 ? " (and " + std::to_string(r.problems.size() - 1) + " more)" : ""),
                       ErrorContext(*store), "restore from a backup, or rebuild the bins named");
    std::printf("store %s is consistent (%d orphan files from interrupted updates, ignored)\n", store->c_str(),
                r.orphan_files);
  });

  auto bin = std::make_shared<std::string>();
  auto* show = atlas.add_subcommand("show", "A bin's convergence table (thesis Table 4.1)");
  show->add_option("store", *store, "Atlas store")->required();
  show->add_option("--bin", *bin, "Bin name, e.g. F_3-6m")->required();
  show->callback([&context, store, bin] {
    (void)parse_bin(*bin, context.settings().atlas);
    const BinSummary b = show_bin(*store, *bin);
    print_convergence(b);
    nlohmann::json conv = nlohmann::json::array();
    for (const MergeMeasures& m : b.convergence) conv.push_back(merge_measures_json(m));
    context.write_summary({{"bin", b.name}, {"members", b.members}, {"convergence", conv}});
  });

  auto report = std::make_shared<AtlasReportRequest>();
  auto report_dir = std::make_shared<std::string>();
  auto* rep =
      atlas.add_subcommand("report", "Self-contained HTML page per bin: members, mean and spread in 3D, convergence");
  rep->add_option("store", report->store, "Atlas store")->required();
  rep->add_option("--bin", report->bin, "One bin, e.g. F_3-6m (default: every bin with members)");
  rep->add_option("-o,--out", *report_dir, "Output folder (created if missing)")->required();
  rep->add_flag("--pdf", report->pdf, "Also write each page as PDF (A4, headless Chromium; [report.pdf])");
  rep->callback([&context, report, report_dir] {
    report->out_dir = *report_dir;
    const AtlasReportRun r = run_atlas_report(*report, context.run());
    for (const auto& p : r.pages) std::printf("%s\n", p.string().c_str());
    nlohmann::json pages = nlohmann::json::array();
    for (const auto& p : r.pages) pages.push_back(p.filename().string());
    context.write_summary({{"bins", r.bins}, {"pages", pages}});
  });

  auto out = std::make_shared<std::string>();
  auto* exp = atlas.add_subcommand("export", "Write a bin's atlas (mean, std, count arrays)");
  exp->add_option("store", *store, "Atlas store")->required();
  exp->add_option("--bin", *bin, "Bin name")->required();
  exp->add_option("-o,--output", *out, "Mesh file (.vtp keeps the arrays)")->required();
  exp->callback([&context, store, bin, out] {
    (void)parse_bin(*bin, context.settings().atlas);
    require_mesh_output(*out, "--output");
    const Atlas at = load_atlas(*store, *bin);
    write_mesh(atlas_to_mesh(at), *out);
    std::printf("bin %s: %d members, %lld vertices -> %s\n", bin->c_str(), at.members,
                static_cast<long long>(at.mesh.V.rows()), out->c_str());
  });
}

}  // namespace cranio::app
