// The follow-up's report.html and metrics.json: the latest visit's
// findings and the trend first, then each measure per visit on its
// reference curve (CI on the cuMIP curve, head circumference on WHO, CVAI
// against the CHOA levels, PAS and AS), and the change pictures.
#include <cranio/core.h>
#include <cranio/core/text_format.h>

#include <cmath>

#include "../compare/compare_outputs.h"
#include "../compare/compare_report_parts.h"
#include "follow_up_internal.h"
#include "outputs.h"

namespace cranio {
namespace pipeline_detail {
namespace {

namespace fs = std::filesystem;

// The band the plots shade: P3-P97, the findings' normal range.
const double kBandZ = z_of_percentile(StandardOptions{}.high_percentile);

std::string num(double x, int digits) {
  return fixed_number(x, digits, "n/a");
}

// "a → b → c" of the visits' values.
template <class F>
std::string arrow(const FollowUpRun& r, F value, int digits) {
  std::string out;
  for (const VisitMeasures& v : r.visits) out += (out.empty() ? "" : " → ") + num(value(v), digits);
  return out;
}

std::vector<double> ages(const FollowUpRun& r) {
  std::vector<double> a;
  for (const VisitMeasures& v : r.visits) a.push_back(v.age_months);
  return a;
}

template <class F>
ChartLine series(const FollowUpRun& r, const std::string& name, F value) {
  ChartLine l{name, {}, {}, false};
  for (const VisitMeasures& v : r.visits)
    if (std::isfinite(value(v))) l.x.push_back(v.age_months), l.y.push_back(value(v));
  return l;
}

template <class F>
void points(LineChart& c, const FollowUpRun& r, F value) {
  for (std::size_t k = 0; k < r.visits.size(); ++k)
    if (std::isfinite(value(r.visits[k])))
      c.points.push_back({"visit " + std::to_string(k + 1), r.visits[k].age_months, value(r.visits[k])});
}

double last_age(const FollowUpRun& r) {
  return r.visits.back().age_months;
}

HtmlPlot hc_plot(const FollowUpRun& r) {
  LineChart c{
      "Head circumference on the WHO standard (" + r.sex + ")", "age (months)", "head circumference (cm)", {}, {}, {}};
  ChartBand band{"P3-P97", {}, {}, {}};
  ChartLine median{"P50", {}, {}, true};
  const double top = std::min(60.0, last_age(r) + 6.0);
  for (double m = std::max(0.0, r.visits.front().age_months - 3.0); m <= top + 1e-9; m += 0.5) {
    const double lo = standard_value_at(-kBandZ, m, r.sex, builtin_who_head_circumference());
    const double hi = standard_value_at(kBandZ, m, r.sex, builtin_who_head_circumference());
    if (!std::isfinite(lo)) continue;
    band.x.push_back(m), band.lo.push_back(lo), band.hi.push_back(hi);
    median.x.push_back(m), median.y.push_back(standard_value_at(0.0, m, r.sex, builtin_who_head_circumference()));
  }
  c.bands = {band};
  auto hc = [](const VisitMeasures& v) { return v.indices.head_circumference_mm / 10.0; };
  c.lines = {median, series(r, "this child", hc)};
  points(c, r, hc);
  return {c.title, line_chart_svg(c), {}};
}

HtmlPlot ci_plot(const FollowUpRun& r) {
  const GrowthReferenceOptions& o = r.settings.compare.indices.reference;
  const GrowthCurve curve = ci_curve(o);
  LineChart c{"Cephalic index on the reference curve (" + r.sex + ", bone-equivalent)",
              "age (months)",
              "cephalic index (%)",
              {},
              {},
              {}};
  ChartBand band{"P3-P97", {}, {}, {}};
  ChartLine mean{"mean", {}, {}, true};
  for (double m = std::max(0.0, r.visits.front().age_months - 3.0); m <= last_age(r) + 6.0; m += 0.5) {
    const double mu = curve.mean_at(m / 12.0, r.sex);
    if (!std::isfinite(mu)) continue;
    band.x.push_back(m), band.lo.push_back(mu - kBandZ * o.ci_sd), band.hi.push_back(mu + kBandZ * o.ci_sd);
    mean.x.push_back(m), mean.y.push_back(mu);
  }
  c.bands = {band};
  auto ci = [](const VisitMeasures& v) { return v.ci_reference.placed ? v.ci_reference.bone_equivalent : NAN; };
  c.lines = {mean, series(r, "this child", ci)};
  points(c, r, ci);
  return {c.title, line_chart_svg(c), {}};
}

HtmlPlot cvai_plot(const FollowUpRun& r) {
  LineChart c{"CVAI against the CHOA levels", "age (months)", "CVAI (%)", {}, {}, {}};
  const std::vector<double> x{std::max(0.0, r.visits.front().age_months - 1.0), last_age(r) + 1.0};
  for (int level = 2; level <= 5; ++level) {
    const double at = kChoaLevelStarts[level - 2];
    c.lines.push_back(
        {strf(level == 5 ? "level %d above %g %%" : "level %d from %g %%", level, at), x, {at, at}, true});
  }
  auto cvai = [](const VisitMeasures& v) { return v.standards.cvai_percent; };
  c.lines.push_back(series(r, "this child", cvai));
  points(c, r, cvai);
  return {c.title, line_chart_svg(c), {}};
}

HtmlPlot scores_plot(const FollowUpRun& r) {
  LineChart c{"Asymmetry scores (thesis 3.14; > 0: the right side flatter)", "age (months)", "score", {}, {}, {}};
  c.lines = {series(r, "PAS (posterior)", [](const VisitMeasures& v) { return v.scores.PAS; }),
             series(r, "AS (anterior)", [](const VisitMeasures& v) { return v.scores.AS; })};
  c.lines.push_back({"0", {ages(r).front(), ages(r).back()}, {0.0, 0.0}, true});
  return {c.title, line_chart_svg(c), {}};
}

HtmlTable visits_table(const FollowUpRun& r) {
  HtmlTable t{"Measures per visit (docs/indices.md)",
              {"visit", "age months", "CVAI %", "CHOA", "CI", "CI z", "HC cm", "HC WHO z", "PAS", "AS", "volume mL"},
              {}};
  for (std::size_t k = 0; k < r.visits.size(); ++k) {
    const VisitMeasures& v = r.visits[k];
    const StandardPlacement& hc = v.standards.head_circumference_who;
    t.rows.push_back({std::to_string(k + 1), num(v.age_months, 1), num(v.standards.cvai_percent, 1),
                      v.standards.choa_level > 0 ? std::to_string(v.standards.choa_level) : "",
                      num(v.indices.cephalic_index, 1), v.ci_reference.placed ? num(v.ci_reference.z, 2) : "",
                      num(v.indices.head_circumference_mm / 10.0, 1), hc.placed ? num(hc.z, 2) : "",
                      num(v.scores.PAS, 3), num(v.scores.AS, 3), num(v.indices.volume_ml, 0)});
  }
  return t;
}

HtmlTable changes_table(const FollowUpRun& r) {
  HtmlTable t{"Changes between visits (a later visit against the one before it; the first against the last)",
              {"from visit", "to visit", "changed area DS(H) t=0.5 %", "registration rms mm", "folder"},
              {}};
  for (const VisitChange& c : r.changes)
    t.rows.push_back({std::to_string(c.from), std::to_string(c.to), num(c.changed_area_percent, 1),
                      num(c.registration_rms_mm, 2), "changes/" + c.folder});
  return t;
}

std::vector<HtmlFigureGroup> change_figures(const FollowUpRun& r, const fs::path& dir) {
  std::vector<HtmlFigureGroup> out;
  for (const VisitChange& c : r.changes) {
    HtmlFigureGroup g{"Curvature change DC(H), visit " + std::to_string(c.from) + " to " + std::to_string(c.to), {}};
    for (const char* view : {"back", "top", "front"})
      if (std::find(c.pictures.begin(), c.pictures.end(), std::string("dc_H_") + view + ".png") != c.pictures.end())
        g.images.push_back(dir / "changes" / c.folder / (std::string("dc_H_") + view + ".png"));
    if (!g.images.empty()) out.push_back(g);
  }
  return out;
}

}  // namespace

std::vector<std::string> follow_up_trend(const FollowUpRun& r) {
  std::string choa;
  for (const VisitMeasures& v : r.visits)
    choa += (choa.empty() ? "" : " → ") + (v.standards.choa_level > 0 ? std::to_string(v.standards.choa_level) : "n/a");
  std::string hc_z;
  for (const VisitMeasures& v : r.visits) {
    const StandardPlacement& p = v.standards.head_circumference_who;
    hc_z += (hc_z.empty() ? "" : " → ") + (p.placed ? strf("%+.2f", p.z) : std::string("n/a"));
  }
  return {"CVAI " +
              arrow(
                  r, [](const VisitMeasures& v) { return v.standards.cvai_percent; }, 1) +
              " %: CHOA level " + choa,
          "CI " + arrow(
                      r, [](const VisitMeasures& v) { return v.indices.cephalic_index; }, 1),
          "HC " +
              arrow(
                  r, [](const VisitMeasures& v) { return v.indices.head_circumference_mm / 10.0; }, 1) +
              " cm: WHO z " + hc_z,
          "PAS " +
              arrow(
                  r, [](const VisitMeasures& v) { return v.scores.PAS; }, 3) +
              ", AS " +
              arrow(
                  r, [](const VisitMeasures& v) { return v.scores.AS; }, 3)};
}

void write_follow_up_report(const FollowUpRun& r, const FollowUpRequest& rq, const Run& settings_run) {
  HtmlReport rep;
  rep.title = "cranio follow-up: " + std::to_string(r.visits.size()) + " visits";
  std::string at;
  for (const VisitMeasures& v : r.visits) at += (at.empty() ? "" : ", ") + num(v.age_months, 1);
  rep.subtitle = std::string(r.sex == "F" ? "girl" : "boy") + "; visits at " + at + " months" +
                 (rq.atlas_store.empty() ? "" : "; each against its atlas bin");
  rep.warnings = r.warnings;
  rep.findings = findings_rows(r.latest_findings);
  for (const std::string& line : r.trend) rep.findings.push_back({"Trend: " + line, "", "", "", "", "", false});
  rep.facts = {{"latest visit", "visit " + std::to_string(r.visits.size()) + ", " + num(r.visits.back().age_months, 1) +
                                    " months: the findings above"},
               {"settings", settings_run.source},
               {"frame", "head frame: +x the patient's left, +y superior, +z anterior; millimetres"},
               {"cranio", version()}};
  rep.tables = {visits_table(r), changes_table(r)};
  rep.plots = {cvai_plot(r), hc_plot(r), ci_plot(r), scores_plot(r)};
  rep.figures = change_figures(r, rq.out_dir);
  if (!r.changes.empty()) {
    const VisitChange& last = r.changes.back();
    rep.summary = {"Curvature change DC(H), visit " + std::to_string(last.from) + " to " + std::to_string(last.to),
                   rep.figures.empty() ? std::vector<fs::path>{} : rep.figures.back().images};
  }
  write_html_report(rep, rq.out_dir / "report.html", r.settings.report.html);
}

}  // namespace pipeline_detail

void to_json(nlohmann::json& j, const FollowUpRun& r) {
  j = {{"sex", r.sex}, {"visits", nlohmann::json::array()}, {"changes", nlohmann::json::array()}};
  for (std::size_t k = 0; k < r.visits.size(); ++k) {
    const VisitMeasures& v = r.visits[k];
    const HeadIndices& ix = v.indices;
    j["visits"].push_back(
        {{"visit", k + 1},
         {"age_months", v.age_months},
         {"surface", v.surface},
         {"cephalic_index", pipeline_detail::finite_or_null(ix.cephalic_index)},
         {"cvai_percent", pipeline_detail::finite_or_null(ix.cvai)},
         {"head_circumference_mm", pipeline_detail::finite_or_null(ix.head_circumference_mm)},
         {"volume_ml", pipeline_detail::finite_or_null(ix.volume_ml)},
         {"AS", v.scores.AS},
         {"PAS", v.scores.PAS},
         {"standards", standard_measures_json(v.standards)},
         {"cephalic_index_reference",
          {{"placed", v.ci_reference.placed},
           {"z", pipeline_detail::finite_or_null(v.ci_reference.placed ? v.ci_reference.z : NAN)},
           {"percentile", pipeline_detail::finite_or_null(v.ci_reference.placed ? v.ci_reference.percentile : NAN)}}},
         {"findings", v.findings}});
  }
  for (const VisitChange& c : r.changes)
    j["changes"].push_back({{"from", c.from},
                            {"to", c.to},
                            {"folder", "changes/" + c.folder},
                            {"changed_area_percent", pipeline_detail::finite_or_null(c.changed_area_percent)},
                            {"registration_rms_mm", c.registration_rms_mm}});
  j["trend"] = r.trend;
  j["latest_findings"] = r.latest_findings;
  nlohmann::json w = nlohmann::json::array();
  for (const auto& [what, why] : r.warnings) w.push_back({{"what", what}, {"why", why}});
  j["warnings"] = w;
  if (r.dicom) j["dicom"] = *r.dicom;  // the CLI's summary (metrics.json is written before the objects)
  j["parameters"] = config_json(to_document(r.settings, "resolved"));
}

}  // namespace cranio
