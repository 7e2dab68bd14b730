// `cranio mesh clean|fill-holes|outer-shell <input> <output>`, and what
// every mesh tool command shares; decimate, smooth, crop and transform are
// in cmd_mesh_edit.cpp. Flags set their settings section, one pipeline
// call, one line of result.
#include <cstdio>
#include <memory>

#include "commands.h"
#include "mesh_tool_cli.h"

namespace cranio::app {

CLI::App* add_mesh_tool(CLI::App& mesh, Context& context, const char* name, const char* help, MeshToolRequest& rq) {
  auto* cmd = mesh.add_subcommand(name, help);
  cmd->add_option("input", rq.input, "Input mesh (PLY, OBJ, STL, OFF, VTP, VTK)")->required();
  cmd->add_option("output", rq.output,
                  "Output mesh (.ply, .obj, .stl, .vtp, .vtk); a textured .obj gets its .mtl and image beside it")
      ->required();
  cmd->add_flag("--ascii", rq.ascii, "Write ASCII PLY/STL instead of binary");
  add_units_option(cmd, context);
  return cmd;
}

void print_mesh_tool_run(const MeshToolRun& r, Context& context) {
  std::printf("%s", mesh_tool_text(r).c_str());
  context.write_summary(r);
}

namespace {

void add_repair_tools(CLI::App& mesh, Context& context) {
  struct CleanArgs {
    MeshToolRequest rq;
  };
  auto c = std::make_shared<CleanArgs>();
  auto* clean = add_mesh_tool(mesh, context, "clean",
                              "Merge duplicate vertices; drop degenerate faces, small components, isolated "
                              "vertices; repair non-manifold edges and vertices",
                              c->rq);
  add_setting<double>(clean, context, "--min-component-fraction",
                      "Keep every component with at least this share of the faces (default: the largest only)",
                      [](Settings& s, const double& fraction) {
                        s.surface.cleanup.keep_largest_component = false;
                        s.surface.cleanup.min_component_fraction = fraction;
                      })
      ->check(CLI::Range(0.0, 1.0));
  clean->callback([&context, c] { print_mesh_tool_run(run_mesh_clean(c->rq, context.run()), context); });

  struct FillArgs {
    MeshToolRequest rq;
  };
  auto f = std::make_shared<FillArgs>();
  auto* fill = add_mesh_tool(mesh, context, "fill-holes", "Close holes up to a perimeter with faired patches", f->rq);
  add_setting<double>(fill, context, "--max-perimeter-mm", "Longest hole boundary filled (default [fill_holes])",
                      [](Settings& s, const double& mm) { s.fill_holes.max_perimeter_mm = mm; })
      ->check(CLI::NonNegativeNumber);
  add_setting_flag(fill, context, "--flat", "Leave the patches flat (no fairing)",
                   [](Settings& s) { s.fill_holes.fair = false; });
  fill->callback([&context, f] { print_mesh_tool_run(run_mesh_fill_holes(f->rq, context.run()), context); });

  auto o = std::make_shared<MeshToolRequest>();
  auto* shell = add_mesh_tool(mesh, context, "outer-shell",
                              "Keep the faces seen from outside (ambient occlusion, thesis 4.2.2)", *o);
  shell->callback([&context, o] { print_mesh_tool_run(run_mesh_outer_shell(*o, context.run()), context); });
}

}  // namespace

void add_mesh_tool_commands(CLI::App& mesh, Context& context) {
  add_repair_tools(mesh, context);
  add_mesh_edit_commands(mesh, context);
}

}  // namespace cranio::app
