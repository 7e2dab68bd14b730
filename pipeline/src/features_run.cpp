// `cranio features`: per-vertex normals, areas and curvatures (thesis
// 3.7-3.9, 3.4.1), with the mean curvature in false colour (3.10, 3.11).
#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <cstdio>

#include "outputs.h"

namespace cranio {

FeaturesRun run_features(const FeaturesRequest& request, const Run& run) {
  const Settings& s = run.settings;
  require_input_path(request.input, "mesh");
  require_mesh_output(request.output, "--output");
  require_output_file(request.csv, "--csv", {".csv"});
  FeaturesRun out;
  PlacedSurface placed = read_in_lps(request.input, request.frame, run);
  out.frame = placed.frame;
  out.units = placed.units;
  out.mesh = std::move(placed.mesh);
  run.info("computing features of " + std::to_string(out.mesh.num_vertices()) + " vertices");
  out.features = compute_features(out.mesh, s.features);
  const MeshFeatures& f = out.features;
  attach_features(out.mesh, f);
  pipeline_detail::colour_by(
      out.mesh, pipeline_detail::curvature_colour(f.H, s.compare.curvature.alpha_principal, s.compare.curvature));
  write_mesh(out.mesh, request.output);
  if (!request.csv.empty()) {
    std::string csv = "x,y,z,nx,ny,nz,area,k1,k2,H,K\n";
    char line[512];
    const Mesh& m = out.mesh;
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
      std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", m.V(v, 0), m.V(v, 1),
                    m.V(v, 2), f.vertex_normals(v, 0), f.vertex_normals(v, 1), f.vertex_normals(v, 2), f.vertex_area(v),
                    f.k1(v), f.k2(v), f.H(v), f.K(v));
      csv += line;
    }
    write_text_atomically(request.csv, csv);
  }
  record_config(run, request.output);
  out.input = request.input;
  out.output = request.output.string();
  return out;
}

void to_json(nlohmann::json& j, const FeaturesRun& r) {
  auto stats = [](const Eigen::VectorXd& x) {
    return nlohmann::json{{"min", x.minCoeff()}, {"max", x.maxCoeff()}, {"mean", x.mean()}};
  };
  const MeshFeatures& f = r.features;
  j = {{"vertices", r.mesh.num_vertices()},
       {"frame", input_frame_json(r.frame)},
       {"input_units", units_json(r.units)},
       {"area_mm2", f.total_area_mm2},
       {"k1", stats(f.k1)},
       {"k2", stats(f.k2)},
       {"H", stats(f.H)},
       {"K", stats(f.K)}};
}

std::string features_text(const FeaturesRun& r) {
  std::string out;
  if (r.frame.method != "code") out += "frame: " + input_frame_text(r.frame) + "\n";
  return out + strf("%s: %lld vertices, area %.1f mm^2, mean H %.5f /mm, mean K %.3g /mm^2 -> %s\n", r.input.c_str(),
                    static_cast<long long>(r.mesh.num_vertices()), r.features.total_area_mm2, r.features.H.mean(),
                    r.features.K.mean(), r.output.c_str());
}

}  // namespace cranio
