// report.html of a comparison: the page surgeons read, self-contained.
#include <cranio/core.h>
#include <cranio/core/text_format.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "compare_outputs.h"
#include "compare_report_parts.h"

namespace cranio::pipeline_detail {
namespace {

namespace fs = std::filesystem;

std::string num(double x, int digits = 3) {
  return fixed_number(x, digits, "unavailable");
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

HtmlTable standards_table(const StandardMeasures& m) {
  HtmlTable t{"Standard measures of a (docs/indices.md)", {"measure", "value", "class or placement"}, {}};
  if (m.choa_level > 0) {
    t.rows.push_back({"CVAI %", num(m.cvai_percent, 1), "CHOA " + choa_level_text(m.choa_level)});
    t.rows.push_back({"CVA mm (diagonal difference)", num(m.cva_mm, 1), ""});
  }
  if (!m.cephalic_index_class.empty())
    t.rows.push_back({"cephalic index %", num(m.cephalic_index, 1), m.cephalic_index_class});
  const StandardPlacement& hc = m.head_circumference_who;
  if (hc.placed)
    t.rows.push_back(
        {"head circumference cm", num(hc.value, 1),
         "WHO z " + num(hc.z, 2) + ", percentile " + num(hc.percentile, 0) + (hc.flag.empty() ? "" : ", " + hc.flag)});
  else
    t.rows.push_back({"head circumference", "", "not on the WHO standard: " + hc.reason});
  return t;
}

HtmlTable ci_table(const ReferencePlacement& p) {
  HtmlTable t{"Cephalic index of a on the reference curve (docs/indices.md)",
              {"age months", "sex", "CI skin %", "CI bone-equivalent %", "reference mean %", "SD %", "z", "percentile"},
              {}};
  if (p.placed)
    t.rows.push_back({num(p.age_months, 1), p.sex, num(p.measured, 1), num(p.bone_equivalent, 1),
                      num(p.reference_mean, 1), num(p.reference_sd, 2), num(p.z, 2), num(p.percentile, 0)});
  return t;
}

// "passed: 98.7 % of b within 5.0 mm of a, median 0.21 mm, turned 2.1 degrees, scale 1.012".
std::string registration_quality_text(const RegistrationQuality& q, const CompareQualityOptions& o) {
  return std::string(q.passed ? "passed" : "FAILED") + ": " + num(100.0 * q.overlap, 1) + " % of b within " +
         num(o.overlap_distance_mm, 1) + " mm of a, median " + num(q.median_mm) + " mm, turned " +
         num(q.rotation_deg, 1) + " degrees, scale " + num(q.scale, 3);
}

// Stated before any number: a wrong orientation invalidates everything
// below it; then what could not be measured, and why.
std::vector<std::pair<std::string, std::string>> warnings(const CompareRun& run, const std::string& b_name) {
  const Comparison& c = run.comparison;
  std::vector<std::pair<std::string, std::string>> top;
  for (const auto& [side, f] : run.frames)
    top.emplace_back("frame of " + side + " (confidence " + f.confidence + ")", input_frame_text(f));
  if (!c.registration.converged)
    top.emplace_back("registration", "did not converge: the correspondences behind DC and DS may be wrong");
  if (!c.quality.passed)
    top.emplace_back("registration quality: " + b_name + " did not land on a",
                     c.quality.failures + "; every measure below may be wrong (--accept-poor-registration)");
  for (const auto& [side, ix] : {std::pair{std::string("a"), c.a_indices}, std::pair{b_name, c.b_indices}}) {
    for (const auto& [index, why] : ix.unavailable) top.emplace_back(index + " of " + side + " unavailable", why);
    if (ix.holes_filled > 0)
      top.emplace_back("holes filled in " + side + " before measuring",
                       std::to_string(ix.holes_filled) + ", " + num(ix.filled_area_mm2, 0) + " mm^2");
  }
  if (!run.ci_reference.placed) top.emplace_back("cephalic index not on its reference curve", run.ci_reference.reason);
  if (!run.pictures_skipped.empty()) top.emplace_back("static pictures", run.pictures_skipped);
  return top;
}

// The first page's pictures: the map that shows the finding, from the back,
// the front and the top (the deviation from the atlas mean, or the
// curvature change from b).
HtmlFigureGroup summary_group(const CompareRun& run, const fs::path& dir) {
  const std::string map = run.atlas ? "atlas_signed_distance_" : "dc_H_";
  HtmlFigureGroup g{run.atlas ? "Signed distance to the atlas mean (mm; negative: flatter)"
                              : "Curvature difference DC(H) between a and b (thesis 3.12)",
                    {}};
  for (const char* view : {"back", "front", "top"})
    for (const auto& p : run.pictures)
      if (p == map + view + ".png") g.images.push_back(dir / p);
  return g;
}

std::string subtitle(const CompareRequest& rq, const CompareRun& run, const std::string& b_text) {
  std::string who = rq.sex == "F" ? "girl" : rq.sex == "M" ? "boy" : "sex not given";
  who += std::isfinite(rq.age_months) ? ", " + num(rq.age_months, 1) + " months" : ", age not given";
  return who + "; compared with " + b_text + (run.atlas ? "" : " (the second surface)");
}

std::vector<HtmlFigureGroup> figure_groups(const CompareRun& run, const fs::path& dir) {
  std::vector<HtmlFigureGroup> out;
  auto group = [&](const std::string& caption, const std::string& prefix) {
    HtmlFigureGroup g{caption, {}};
    for (const auto& p : run.pictures)
      if (p.rfind(prefix, 0) == 0) g.images.push_back(dir / p);
    if (!g.images.empty()) out.push_back(g);
  };
  group("Mean curvature c(H) of a (thesis 3.10, 3.11)", "a_H_");
  group("Curvature difference DC(H) (thesis 3.12)", "dc_H_");
  group("Signed distance to the atlas mean (mm)", "atlas_signed_distance_");
  group("z-score against the atlas", "atlas_z_");
  return out;
}

}  // namespace

void write_comparison_report(const CompareRun& run, const CompareRequest& rq, const Run& settings_run) {
  const Comparison& c = run.comparison;
  const Settings& s = settings_run.settings;
  const RegistrationResult& reg = c.registration;
  const std::string b_name = run.atlas ? "atlas " + run.atlas->bin : "b";
  // File names may name the patient: only with --keep-identifiers.
  const std::string a_text = rq.keep_identifiers ? fs::path(rq.a).filename().string() : "scan a";
  const std::string b_text =
      run.atlas ? "atlas bin " + run.atlas->bin + ", " + std::to_string(run.atlas->members) + " members"
                : (rq.keep_identifiers ? fs::path(rq.b).filename().string() : "scan b");
  HtmlReport rep;
  rep.title = "cranio comparison: " + a_text + " vs " + b_text;
  rep.subtitle = subtitle(rq, run, b_text);
  rep.warnings = warnings(run, b_name);
  rep.findings = findings_rows(run.findings);
  rep.summary = summary_group(run, rq.out_dir);
  rep.facts = {{"a", a_text},
               {"b", b_text},
               {"registration", mode_name(reg.mode) + " CPD, rms " + num(reg.rms) + " mm, " +
                                    (reg.converged ? "converged" : "NOT converged")},
               {"registration quality", registration_quality_text(c.quality, s.compare.quality)},
               {"settings", settings_run.source},
               {"frame", "head frame: +x the patient's left, +y superior, +z anterior; millimetres"},
               {"cranio", version()}};
  rep.tables = {standards_table(run.standards)};
  if (run.atlas) rep.tables.push_back(deviation_table(run.atlas->deviation));
  rep.plots = measure_plots(run, s);
  rep.surfaces = comparison_surfaces(run, s);
  rep.figures = figure_groups(run, rq.out_dir);
  rep.method_tables = {scores_table(c, b_name, s.compare), ci_table(run.ci_reference), changed_area_table(c.changed)};
  rep.method_plots = method_plots(run, s);
  write_html_report(rep, rq.out_dir / "report.html", s.report.html);
}

}  // namespace cranio::pipeline_detail
