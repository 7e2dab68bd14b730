// `cranio features <mesh> -o out.vtp [--csv per_vertex.csv]`: per-vertex
// normals, areas and curvatures (thesis 3.7-3.9, 3.4.1), with the mean
// curvature in false colour (3.10, 3.11).
#include <cranio/compare.h>
#include <cranio/core.h>
#include <cranio/surface.h>

#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

void add_features_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("features", "Per-vertex normals, areas and curvatures of a surface");
  struct Args {
    std::string input, output, csv;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("mesh", a->input, "Surface mesh")->required();
  cmd->add_option("-o,--output", a->output, "Mesh with the features as per-vertex arrays (.vtp recommended)")
      ->required();
  cmd->add_option("--csv", a->csv, "Per-vertex CSV: x, y, z, nx, ny, nz, area, k1, k2, H, K");
  cmd->callback([&context, a] {
    const Settings& s = context.settings();
    Mesh m = read_mesh(a->input);
    context.info("computing features of " + std::to_string(m.num_vertices()) + " vertices");
    const MeshFeatures f = compute_features(m, s.features);
    attach_features(m, f);
    m.colors.resize(m.V.rows(), 3);
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
      const Eigen::Vector3d rgb =
          false_color(normalised_curvature(f.H(v), s.compare.alpha_principal, s.compare.negative_curvature));
      m.colors.row(v) = (rgb * 255.0).array().round().cast<std::uint8_t>().transpose();
    }
    write_mesh(m, a->output);
    if (!a->csv.empty()) {
      std::string csv = "x,y,z,nx,ny,nz,area,k1,k2,H,K\n";
      char line[512];
      for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
        std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", m.V(v, 0),
                      m.V(v, 1), m.V(v, 2), f.vertex_normals(v, 0), f.vertex_normals(v, 1), f.vertex_normals(v, 2),
                      f.vertex_area(v), f.k1(v), f.k2(v), f.H(v), f.K(v));
        csv += line;
      }
      write_text_atomically(a->csv, csv);
    }
    context.record_config(a->output);
    auto stats = [](const Eigen::VectorXd& x) {
      return nlohmann::json{{"min", x.minCoeff()}, {"max", x.maxCoeff()}, {"mean", x.mean()}};
    };
    const nlohmann::json j = {{"vertices", m.num_vertices()},
                              {"area_mm2", f.total_area_mm2},
                              {"k1", stats(f.k1)},
                              {"k2", stats(f.k2)},
                              {"H", stats(f.H)},
                              {"K", stats(f.K)}};
    std::printf("%s: %lld vertices, area %.1f mm^2, mean H %.5f /mm, mean K %.3g /mm^2 -> %s\n", a->input.c_str(),
                static_cast<long long>(m.num_vertices()), f.total_area_mm2, f.H.mean(), f.K.mean(), a->output.c_str());
    context.write_summary(j);
  });
}

}  // namespace cranio::app
