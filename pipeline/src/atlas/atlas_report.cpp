// `cranio atlas report`: a bin's page for the team that keeps the atlas.
// Members by age and sex (from the catalog; no identifier is stored), the
// mean surface with its per-vertex spread in 3D, and the convergence
// measures of thesis 4.6-4.9 (Table 4.1) plotted against the member count.
#include <cranio/core.h>
#include <cranio/pipeline.h>

#include <cmath>
#include <map>

#include "outputs.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;

std::string num(double x, int digits) {
  return fixed_number(x, digits);
}

// Members per whole month of age and sex.
HtmlTable members_table(const BinSummary& b) {
  std::map<int, std::map<std::string, int>> counts;
  int unknown = 0;
  for (const BinMember& m : b.roster) {
    if (!std::isfinite(m.age_months)) {
      ++unknown;
      continue;
    }
    ++counts[static_cast<int>(std::floor(m.age_months))][m.sex];
  }
  HtmlTable t{"Members by age and sex (" + std::to_string(b.roster.size()) + " members)",
              {"age (months)", "F", "M", "all"},
              {}};
  for (const auto& [month, by_sex] : counts) {
    const int f = by_sex.count("F") ? by_sex.at("F") : 0, m = by_sex.count("M") ? by_sex.at("M") : 0;
    t.rows.push_back({std::to_string(month) + "-" + std::to_string(month + 1), std::to_string(f), std::to_string(m),
                      std::to_string(f + m)});
  }
  if (unknown > 0) t.rows.push_back({"age not recorded", "", "", std::to_string(unknown)});
  return t;
}

HtmlTable convergence_table(const BinSummary& b) {
  HtmlTable t{"Convergence: the change each merge made (thesis Table 4.1, formulas 4.6-4.9)",
              {"members", "coordinate change mm (4.6)", "normal change rad (4.7)", "mean curvature change 1/mm (4.8)",
               "gaussian curvature change 1/mm^2 (4.9)", "registration rms mm", "converged"},
              {}};
  for (const MergeMeasures& m : b.convergence)
    if (m.members > 1)
      t.rows.push_back({std::to_string(m.members), num(m.d_coordinate, 4), num(m.d_normal, 5), num(m.d_mean, 6),
                        num(m.d_gaussian, 7), num(m.registration_rms, 3), m.registration_converged ? "yes" : "NO"});
  return t;
}

std::vector<HtmlPlot> convergence_plots(const BinSummary& b) {
  const struct {
    const char* title;
    const char* unit;
    double MergeMeasures::*field;
  } measures[] = {{"coordinate change (4.6)", "mm", &MergeMeasures::d_coordinate},
                  {"normal change (4.7)", "rad", &MergeMeasures::d_normal},
                  {"mean curvature change (4.8)", "1/mm", &MergeMeasures::d_mean},
                  {"gaussian curvature change (4.9)", "1/mm^2", &MergeMeasures::d_gaussian}};
  std::vector<HtmlPlot> out;
  for (const auto& m : measures) {
    LineChart c{std::string("Convergence: ") + m.title + " against the member count",
                "members after the merge",
                std::string(m.title) + " (" + m.unit + ")",
                {{m.title, {}, {}, false}},
                {},
                {}};
    for (const MergeMeasures& mm : b.convergence)
      if (mm.members > 1) c.lines[0].x.push_back(mm.members), c.lines[0].y.push_back(mm.*(m.field));
    out.push_back({c.title, line_chart_svg(c), {}});
  }
  return out;
}

// The mean surface with its spread (std, mm), members covering each vertex
// and, after the second pass, the mean's bias.
ViewerSurface mean_surface(const Atlas& at, const std::string& bin) {
  ViewerSurface s{"mean", "atlas mean " + bin, at.mesh, {}, {}, {}, {}};
  s.mesh.colors.resize(0, 3);
  const Eigen::VectorXd std_mm = at.std_mm();
  const double top = std_mm.size() > 0 && std_mm.allFinite() ? std::max(std_mm.maxCoeff(), 0.1) : 1.0;
  s.maps.push_back({"std", "spread of the members about the mean (std)", "mm", MapKind::Sequential, std_mm, 0.0, top});
  if (at.spread_count.size() == at.mesh.V.rows())
    s.maps.push_back({"count", "members covering the vertex", "members", MapKind::Sequential, at.spread_count, 0.0,
                      static_cast<double>(at.members)});
  if (at.spread_bias_mm.size() == at.mesh.V.rows()) {
    const double b = std::max(at.spread_bias_mm.cwiseAbs().maxCoeff(), 0.1);
    s.maps.push_back(
        {"bias", "mean deviation of the members from the mean", "mm", MapKind::Diverging, at.spread_bias_mm, -b, b});
  }
  return s;
}

HtmlReport bin_page(const std::string& store, const std::string& bin, const Run& run) {
  const BinSummary b = show_bin(store, bin);
  Atlas at = load_atlas(store, bin);
  at.mesh.frame = Frame::Lps;
  HtmlReport rep;
  rep.title = "cranio atlas: bin " + bin;
  if (b.statistic == "streaming")
    rep.warnings.emplace_back("spread",
                              "the streaming statistic, which reads low (docs/atlas.md); the second pass "
                              "measures it properly");
  if (b.members < 3) rep.warnings.emplace_back("members", "fewer than 3: the spread is not meaningful yet");
  rep.facts = {
      {"bin", bin},
      {"members", std::to_string(b.members)},
      {"revision", std::to_string(b.revision)},
      {"updated", b.updated},
      {"spread statistic", b.statistic},
      {"vertices", std::to_string(at.mesh.V.rows())},
      {"frame", "stored in LPS; shown in the head frame (+x the patient's left, +y superior, +z anterior); mm"},
      {"settings", run.source},
      {"cranio", version()}};
  rep.tables = {members_table(b), convergence_table(b)};
  rep.plots = convergence_plots(b);
  // The viewer's views are in the head frame (+x left, +y superior, +z anterior).
  ViewerSurface s = mean_surface(at, bin);
  s.mesh = transformed(s.mesh, lps_to_head(s.mesh.V.colwise().mean().transpose()));
  rep.surfaces = {s};
  return rep;
}

}  // namespace

AtlasReportRun run_atlas_report(const AtlasReportRequest& rq, const Run& run) {
  require_input_path(rq.store, "store");
  require_output_folder(rq.out_dir, "--out");
  AtlasReportRun out;
  if (!rq.bin.empty()) {
    out.bins = {parse_bin(rq.bin, run.settings.atlas).name()};
  } else {
    for (const BinSummary& b : list_store(rq.store))
      if (b.members > 0) out.bins.push_back(b.name);
  }
  if (out.bins.empty())
    throw InputError("the store has no bin with members", ErrorContext(rq.store),
                     "add scans with cranio atlas add or ingest");
  pipeline_detail::make_output_folder(rq.out_dir);
  for (const std::string& bin : out.bins) {
    const fs::path page = rq.out_dir / ("atlas_" + bin + ".html");
    write_html_report(bin_page(rq.store, bin, run), page, run.settings.report.html);
    out.pages.push_back(page);
    if (rq.pdf) {
      const fs::path pdf = rq.out_dir / ("atlas_" + bin + ".pdf");
      print_pdf(page, pdf, run.settings.report.chromium);
      out.pages.push_back(pdf);
    }
  }
  record_config(run, rq.out_dir);
  return out;
}

}  // namespace cranio
