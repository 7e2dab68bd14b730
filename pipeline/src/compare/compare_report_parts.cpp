// Plots and viewer surfaces of a comparison's report. Everything is in the
// head frame (+x left, +y superior, +z anterior), mm.
#include "compare_report_parts.h"

#include <cranio/core.h>

#include <algorithm>
#include <cmath>

#include "compare_outputs.h"
#include "outputs.h"

namespace cranio::pipeline_detail {
namespace {

std::vector<HistogramBand> thesis_bands(const NormalHistogramOptions& o) {
  return {{"LAFS", 30, 90, o.anterior_elevation_min_deg, o.anterior_elevation_max_deg},
          {"RAFS", 90, 150, o.anterior_elevation_min_deg, o.anterior_elevation_max_deg},
          {"LPFS", -90, -30, o.posterior_elevation_min_deg, o.posterior_elevation_max_deg},
          {"RPFS", -150, -90, o.posterior_elevation_min_deg, o.posterior_elevation_max_deg}};
}

HtmlPlot histogram_plot(const std::string& caption, const NormalHistogram& h, const NormalHistogramOptions& o) {
  return {caption, histogram_svg(h, thesis_bands(o), Palette::Thesis),
          histogram_svg(h, thesis_bands(o), Palette::ColourBlindSafe)};
}

HtmlPlot changed_area_plot(const ChangedArea& ds) {
  LineChart c{"Relative changed surface area DS against the threshold t (thesis Tables 3.3-3.5)",
              "threshold t on DC (dimensionless)",
              "DS (share of the surface area)",
              {},
              {},
              {}};
  const char* names[] = {"max curvature k1", "min curvature k2", "mean curvature H", "gaussian curvature K"};
  for (int k = 0; k < 4; ++k) {
    ChartLine l{names[k], ds.thresholds, {}, k == 3};
    for (const auto& row : ds.ds) l.y.push_back(row[static_cast<std::size_t>(k)]);
    c.lines.push_back(l);
  }
  return {c.title, line_chart_svg(c), {}};
}

// The CI curve (bone-equivalent, cuMIP) with +-1 and +-2 SD bands, and the
// subject's point when age and sex are known.
HtmlPlot ci_plot(const ReferencePlacement& p, const Settings& s) {
  const GrowthReferenceOptions& ro = s.compare.indices.reference;
  const GrowthCurve curve = ci_curve(ro);
  const double max_months =
      std::min(12.0 * curve.age_years.back(), std::max(36.0, p.placed ? p.age_months + 12.0 : 0.0));
  LineChart c{"Cephalic index on the reference curve" + std::string(p.placed ? " (" + p.sex + ")" : ""),
              "age (months)",
              "cephalic index (bone-equivalent, %)",
              {},
              {},
              {}};
  const std::vector<std::string> sexes =
      p.placed ? std::vector<std::string>{p.sex} : std::vector<std::string>{"F", "M"};
  for (const std::string& sex : sexes) {
    ChartLine mean{"mean, " + sex, {}, {}, sex == "M"};
    ChartBand b2{"P2.3-P97.7 (2 SD), " + sex, {}, {}, {}}, b1{"P16-P84 (1 SD), " + sex, {}, {}, {}};
    for (double m = 0.0; m <= max_months + 1e-9; m += 1.0) {
      const double mu = curve.mean_at(m / 12.0, sex);
      if (!std::isfinite(mu)) continue;
      mean.x.push_back(m), mean.y.push_back(mu);
      for (auto [band, k] : {std::pair{&b2, 2.0}, std::pair{&b1, 1.0}}) {
        band->x.push_back(m);
        band->lo.push_back(mu - k * ro.ci_sd);
        band->hi.push_back(mu + k * ro.ci_sd);
      }
    }
    c.lines.push_back(mean);
    if (p.placed) c.bands = {b2, b1};
  }
  if (p.placed) c.points.push_back({"scan a: P" + strf("%.0f", p.percentile), p.age_months, p.bone_equivalent});
  return {c.title + (p.placed ? "" : ": not placed (" + p.reason + ")"), line_chart_svg(c), {}};
}

ViewerMap unit_map(const std::string& key, const std::string& title, const Eigen::VectorXd& values) {
  return {key, title, "", MapKind::Sequential, values, 0.0, 1.0};
}

}  // namespace

std::vector<HtmlFinding> findings_rows(const std::vector<Finding>& findings) {
  auto num = [](double x, int digits) { return fixed_number(x, digits, ""); };
  std::vector<HtmlFinding> out;
  for (const Finding& f : findings) {
    const int digits = f.unit == "mL" ? 0 : (f.measure.find("asymmetry") != std::string::npos ? 3 : 1);
    out.push_back({f.sentence,
                   std::isfinite(f.value) ? num(f.value, digits) + (f.unit.empty() ? "" : " " + f.unit) : "",
                   f.normal_range, std::isfinite(f.z) ? num(f.z, 2) : "",
                   std::isfinite(f.percentile) ? "P" + num(f.percentile, 0) : "", f.severity, f.outside_normal});
  }
  return out;
}

std::vector<HtmlPlot> measure_plots(const CompareRun& run, const Settings& s) {
  return {ci_plot(run.ci_reference, s)};
}

std::vector<HtmlPlot> method_plots(const CompareRun& run, const Settings& s) {
  const Comparison& c = run.comparison;
  const std::string b = run.atlas ? "atlas mean" : "b";
  return {histogram_plot("Weighted normal histogram of a (thesis 3.13), flatness bands outlined",
                         c.a_thesis_scores.histogram, s.compare.histogram),
          histogram_plot("Weighted normal histogram of " + b + " (thesis 3.13)", c.b_thesis_scores.histogram,
                         s.compare.histogram),
          changed_area_plot(c.changed)};
}

std::vector<ViewerSurface> comparison_surfaces(const CompareRun& run, const Settings& s) {
  const Comparison& c = run.comparison;
  const CurvatureOptions& o = s.compare.curvature;
  const double ap = o.alpha_principal;
  ViewerSurface a{"a", "scan a", c.a_head, {}, {}, {}, {}};
  a.maps = {unit_map("cH", "mean curvature c(H) (thesis 3.10, 3.11)", curvature_colour(c.a_features.H, ap, o)),
            unit_map("DC_H", "curvature difference DC(H) (thesis 3.12)", c.dc.H),
            unit_map("DC_k1", "curvature difference DC(k1)", c.dc.k1),
            unit_map("DC_k2", "curvature difference DC(k2)", c.dc.k2),
            unit_map("DC_K", "curvature difference DC(K)", c.dc.K)};
  if (const auto uv = c.a_head.arrays.find(kTextureUvArray);
      uv != c.a_head.arrays.end() && !run.a_texture.image.empty()) {
    a.photo_image = run.a_texture.image;
    a.photo_extension = run.a_texture.image_extension;
    a.photo_uv = uv->second;
  }
  ViewerSurface b{"b", "scan b", c.b_head, {}, {}, {}, {}};
  if (run.atlas) {
    b = {"b", "atlas mean " + run.atlas->bin + " placed on scan a", run.atlas->moved.mesh, {}, {}, {}, {}};
    b.mesh.colors.resize(0, 3);
    const Eigen::VectorXd& sd = run.atlas->deviation.signed_distance_mm;
    const CoveredRange r = covered_range(sd);
    const double span = r.count > 0 ? std::max({std::abs(r.min), std::abs(r.max), 0.5}) : 1.0;
    const double zc = s.report.z_clamp;
    b.maps.push_back({"signed_distance", "signed distance of scan a from the atlas mean (negative: flatter)", "mm",
                      MapKind::Diverging, sd, -span, span});
    b.maps.push_back(
        {"z", "z-score of scan a against the atlas", "SD", MapKind::Diverging, run.atlas->deviation.z, -zc, zc});
  }
  if (c.b_features.H.size() == b.mesh.V.rows())
    b.maps.insert(b.maps.begin(),
                  unit_map("cH", "mean curvature c(H) (thesis 3.10, 3.11)", curvature_colour(c.b_features.H, ap, o)));
  return {a, b};
}

}  // namespace cranio::pipeline_detail
