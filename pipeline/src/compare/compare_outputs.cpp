// The per-vertex files and pictures of a comparison. Everything is in the
// subject's head frame (+x left, +y superior, +z anterior), mm.
#include "compare_outputs.h"

#include <cranio/core.h>
#include <cranio/io.h>

#include <algorithm>
#include <cstdio>

#include "outputs.h"

namespace cranio::pipeline_detail {
namespace {

namespace fs = std::filesystem;

Mesh with_features(Mesh m, const MeshFeatures& f) {
  attach_features(m, f);
  return m;
}

Mesh coloured(Mesh m, const Eigen::VectorXd& c) {
  colour_by(m, c);
  return m;
}

void write_per_vertex_csv(const Comparison& c, const fs::path& file) {
  const Mesh& ha = c.a_head;
  const MeshFeatures& fa = c.a_features;
  const CurvatureDifferences& dc = c.dc;
  std::string csv = "index,x,y,z,nx,ny,nz,area,k1,k2,H,K,partner,DC_k1,DC_k2,DC_H,DC_K\n";
  char line[640];
  for (Eigen::Index v = 0; v < ha.V.rows(); ++v) {
    std::snprintf(line, sizeof line,
                  "%lld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.6g,%.6g,%.6g,%.6g\n",
                  static_cast<long long>(v), ha.V(v, 0), ha.V(v, 1), ha.V(v, 2), fa.vertex_normals(v, 0),
                  fa.vertex_normals(v, 1), fa.vertex_normals(v, 2), fa.vertex_area(v), fa.k1(v), fa.k2(v), fa.H(v),
                  fa.K(v), c.registration.correspondence(v), dc.k1(v), dc.k2(v), dc.H(v), dc.K(v));
    csv += line;
  }
  write_text_atomically(file, csv);
}

// The atlas mean on the scan with its deviation arrays.
Mesh deviation_mesh(const AtlasComparison& a) {
  Mesh m = atlas_to_mesh(a.moved);
  m.arrays["signed_distance_mm"] = a.deviation.signed_distance_mm;
  m.arrays["z"] = a.deviation.z;
  return m;
}

}  // namespace

void write_comparison_maps(const CompareRun& run, const fs::path& dir, const Settings& s) {
  const Comparison& c = run.comparison;
  const CompareOptions& o = s.compare;
  Mesh va = with_features(c.a_head, c.a_features);
  va.arrays["DC_k1"] = c.dc.k1;
  va.arrays["DC_k2"] = c.dc.k2;
  va.arrays["DC_H"] = c.dc.H;
  va.arrays["DC_K"] = c.dc.K;
  va.arrays["partner_distance_mm"] = c.registration.match_distance;
  // The maps as 32-bit floats: 7 digits are more than a curvature carries,
  // and the file a user opens is half the size ([compare.outputs] float_maps).
  const MeshWriteOptions vtp{false, s.compare_outputs.float_maps};
  write_mesh(va, dir / "a_features.vtp", vtp);
  if (run.atlas) write_mesh(deviation_mesh(*run.atlas), dir / "atlas_deviation.vtp", vtp);
  if (!s.compare_outputs.all) return;
  // On request: the per-map files of the thesis's MeshLab workflow.
  write_mesh(with_features(c.b_head, c.b_features), dir / "b_features.vtp", vtp);
  const struct {
    const char* name;
    const Eigen::VectorXd *ka, *kb, *d;
    double alpha;
  } maps[] = {{"k1", &c.a_features.k1, &c.b_features.k1, &c.dc.k1, o.curvature.alpha_principal},
              {"k2", &c.a_features.k2, &c.b_features.k2, &c.dc.k2, o.curvature.alpha_principal},
              {"H", &c.a_features.H, &c.b_features.H, &c.dc.H, o.curvature.alpha_principal},
              {"K", &c.a_features.K, &c.b_features.K, &c.dc.K, o.curvature.alpha_gaussian}};
  for (const auto& mp : maps) {
    const std::string name(mp.name);
    write_mesh(coloured(c.a_head, curvature_colour(*mp.ka, mp.alpha, o.curvature)), dir / ("a_" + name + ".ply"));
    write_mesh(coloured(c.b_head, curvature_colour(*mp.kb, mp.alpha, o.curvature)), dir / ("b_" + name + ".ply"));
    write_mesh(coloured(c.a_head, *mp.d), dir / ("dc_" + name + ".ply"));
  }
  write_per_vertex_csv(c, dir / "per_vertex.csv");
  if (run.atlas) {
    // z mapped onto [0, 1] over [-z_clamp, z_clamp] for the false colour.
    const double zc = s.report.z_clamp;
    const Eigen::VectorXd colour =
        run.atlas->deviation.z.unaryExpr([zc](double z) { return 0.5 + std::clamp(z, -zc, zc) / (2.0 * zc); });
    // (NaN, not covered by the scan, stays NaN and is drawn grey.)
    write_mesh(coloured(run.atlas->moved.mesh, colour), dir / "atlas_z.ply");
  }
}

void draw_comparison_pictures(CompareRun& run, const fs::path& dir, const Settings& s) {
  const Comparison& c = run.comparison;
  write_histogram_png(c.a_thesis_scores.histogram, dir / "a_normal_histogram.png", s.report.heatmap);
  write_histogram_png(c.b_thesis_scores.histogram, dir / "b_normal_histogram.png", s.report.heatmap);
  // Five views each, all in one headless Chromium run (no X display needed).
  std::vector<RenderJob> jobs;
  const double alpha = s.compare.curvature.alpha_principal;
  jobs.push_back({"a_H", c.a_head, curvature_colour(c.a_features.H, alpha, s.compare.curvature),
                  ColourMap::ThesisFalseColour, 0.0, 1.0, "c(H)"});
  jobs.push_back({"dc_H", c.a_head, c.dc.H, ColourMap::ThesisFalseColour, 0.0, 1.0, "DC(H)"});
  if (run.atlas) {
    const Mesh& m = run.atlas->moved.mesh;
    const Eigen::VectorXd& sd = run.atlas->deviation.signed_distance_mm;
    const CoveredRange r = covered_range(sd);
    if (r.count > 0)
      jobs.push_back({"atlas_signed_distance", m, sd, ColourMap::Diverging, r.min, r.max, "signed distance (mm)"});
    jobs.push_back(
        {"atlas_z", m, run.atlas->deviation.z, ColourMap::Diverging, -s.report.z_clamp, s.report.z_clamp, "z-score"});
  }
  RenderOptions ro = s.report.render;
  ro.palette = s.report.html.palette;
  const RenderResult r = render_views(jobs, dir, ro, s.report.chromium);
  if (!r.rendered) run.pictures_skipped = r.skipped_reason;
  for (const auto& f : r.files) run.pictures.push_back(f.filename().string());
}

}  // namespace cranio::pipeline_detail
