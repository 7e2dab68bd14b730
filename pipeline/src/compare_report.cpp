// report.html of a comparison: the page surgeons read.
#include <cranio/core.h>

#include <cstdio>
#include <tuple>

#include "compare_outputs.h"

namespace cranio::pipeline_detail {
namespace {

namespace fs = std::filesystem;

std::string num(double x, int digits = 3) {
  if (!std::isfinite(x)) return "unavailable";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, x);
  return text;
}

HtmlTable scores_table(const Comparison& c, const std::string& b_name, const CompareOptions& o) {
  const std::string measure = o.flatness_measure == FlatnessMeasure::SectorVolume
                                  ? "share of the head volume per sector, %"
                                  : "thesis 3.13/3.14 c(H) weights";
  HtmlTable t{"Flatness (" + measure + ") and asymmetry (AS < 0: left flatter), clinical indices",
              {"", "LAFS", "RAFS", "AS", "LPFS", "RPFS", "PAS", "CI", "CVAI %", "HC mm", "volume ml"},
              {}};
  const double scale = o.flatness_measure == FlatnessMeasure::SectorVolume ? 100.0 : 1.0;
  for (const auto& [name, f, ix] :
       {std::tuple{std::string("a"), c.a_scores, c.a_indices}, std::tuple{b_name, c.b_scores, c.b_indices}})
    t.rows.push_back({name, num(f.LAFS * scale, 2), num(f.RAFS * scale, 2), num(f.AS, 4), num(f.LPFS * scale, 2),
                      num(f.RPFS * scale, 2), num(f.PAS, 4), num(ix.cephalic_index, 1), num(ix.cvai, 2),
                      num(ix.head_circumference_mm, 1), num(ix.volume_ml, 0)});
  return t;
}

HtmlTable changed_area_table(const ChangedArea& ds) {
  HtmlTable t{"Relative changed surface area DS (thesis Tables 3.3-3.5)", {"t", "max", "min", "mean", "gaussian"}, {}};
  for (std::size_t i = 0; i < ds.thresholds.size(); ++i)
    t.rows.push_back(
        {num(ds.thresholds[i], 2), num(ds.ds[i][0], 4), num(ds.ds[i][1], 4), num(ds.ds[i][2], 4), num(ds.ds[i][3], 4)});
  return t;
}

HtmlTable deviation_table(const AtlasDeviation& d) {
  return {"Deviation from the norm (negative: inside the atlas mean)",
          {"", "min", "max", "mean"},
          {{"signed distance mm", num(d.signed_distance_mm.minCoeff(), 2), num(d.signed_distance_mm.maxCoeff(), 2),
            num(d.signed_distance_mm.mean(), 2)},
           {"z-score", num(d.z.minCoeff(), 2), num(d.z.maxCoeff(), 2), ""}}};
}

}  // namespace

void write_comparison_report(const CompareRun& run, const CompareRequest& rq, const Run& settings_run) {
  const Comparison& c = run.comparison;
  const RegistrationResult& reg = c.registration;
  const std::string b_name = run.atlas ? "atlas " + run.atlas->bin : "b";
  HtmlReport rep;
  rep.title = "cranio comparison: " + fs::path(rq.a).filename().string() + " vs " +
              (run.atlas ? rq.atlas_store + " (" + run.atlas->bin + ")" : fs::path(rq.b).filename().string());
  rep.facts = {{"a", rq.a},
               {"b", run.atlas ? rq.atlas_store + ", bin " + run.atlas->bin + ", " +
                                     std::to_string(run.atlas->members) + " members"
                               : rq.b},
               {"registration", mode_name(reg.mode) + " CPD, rms " + num(reg.rms) + " mm, " +
                                    (reg.converged ? "converged" : "NOT converged")},
               {"settings", settings_run.source},
               {"cranio", version()}};
  // The frames first: a wrong orientation invalidates every number below;
  // then what could not be measured, and why.
  std::vector<std::pair<std::string, std::string>> top;
  for (const auto& [side, f] : run.frames) top.emplace_back("frame of " + side, input_frame_text(f));
  for (const auto& [side, ix] : {std::pair{std::string("a"), c.a_indices}, std::pair{b_name, c.b_indices}}) {
    for (const auto& [index, why] : ix.unavailable) top.emplace_back(index + " of " + side + " unavailable", why);
    if (ix.holes_filled > 0)
      top.emplace_back("holes filled in " + side + " before measuring",
                       std::to_string(ix.holes_filled) + ", " + num(ix.filled_area_mm2, 0) + " mm^2");
  }
  rep.facts.insert(rep.facts.begin(), top.begin(), top.end());
  rep.tables.push_back(scores_table(c, b_name, settings_run.settings.compare));
  rep.tables.push_back(changed_area_table(c.changed));
  if (run.atlas) rep.tables.push_back(deviation_table(run.atlas->deviation));
  auto group = [&](const std::string& caption, const std::string& prefix) {
    HtmlFigureGroup g{caption, {}};
    for (const auto& p : run.pictures)
      if (p.rfind(prefix, 0) == 0) g.images.push_back(p);
    if (!g.images.empty()) rep.figures.push_back(g);
  };
  group("Mean curvature c(H) of a (thesis 3.10, 3.11)", "a_H_");
  group("Curvature difference DC(H) (thesis 3.12)", "dc_H_");
  group("Signed distance to the atlas mean", "atlas_signed_distance_");
  group("z-score against the atlas", "atlas_z_");
  rep.figures.push_back(
      {"Weighted normal histograms (thesis 3.13)", {"a_normal_histogram.png", "b_normal_histogram.png"}});
  rep.note = run.pictures_skipped;
  write_html_report(rep, rq.out_dir / "report.html");
}

}  // namespace cranio::pipeline_detail
