// `cranio features <mesh> -o out.vtp [--csv per_vertex.csv]`: per-vertex
// normals, areas and curvatures, with c(H) as colours.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

void add_features_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("features", "Per-vertex normals, areas and curvatures of a surface");
  struct Args {
    std::string input, output, csv;
    FrameRequest frame;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("mesh", a->input, "Surface mesh")->required();
  cmd->add_option("-o,--output", a->output, "Mesh with the features as per-vertex arrays (.vtp recommended)")
      ->required();
  cmd->add_option("--csv", a->csv, "Per-vertex CSV: x, y, z, nx, ny, nz, area, k1, k2, H, K");
  add_frame_options(cmd, a->frame);
  add_units_option(cmd, context);
  add_ct_options(cmd, context);
  cmd->callback([&context, a] {
    const FeaturesRun r = run_features({a->input, a->frame, a->output, a->csv}, context.run());
    std::printf("%s", features_text(r).c_str());
    context.write_summary(r);
  });
}

}  // namespace cranio::app
