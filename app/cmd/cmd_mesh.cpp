// `cranio mesh info` and `cranio mesh convert`; the editing tools are in
// cmd_mesh_tools.cpp.
#include <cranio/core.h>
#include <cranio/pipeline.h>

#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

void add_mesh_commands(CLI::App& app, Context& context) {
  auto* mesh = app.add_subcommand("mesh", "Inspect, convert, repair and edit meshes");
  mesh->require_subcommand(1);

  auto* info = mesh->add_subcommand("info", "Report size and topology of a mesh (PLY, OBJ, STL, OFF, VTP, VTK)");
  auto info_path = std::make_shared<std::string>();
  info->add_option("mesh", *info_path, "Mesh file")->required();
  info->callback([&context, info_path] {
    const Mesh m = read_mesh(*info_path);
    const MeshInfo mi = mesh_info(m, context.settings().mesh_info);
    std::printf("%s\n%s", info_path->c_str(), mesh_info_text(mi).c_str());
    nlohmann::json j = mesh_info_json(mi);
    j["file"] = *info_path;
    context.write_summary(j);
  });

  auto* convert = mesh->add_subcommand("convert", "Convert a mesh between formats, keeping arrays and colours");
  struct ConvertArgs {
    std::string input, output;
    bool ascii = false;
  };
  auto args = std::make_shared<ConvertArgs>();
  convert->add_option("input", args->input, "Input mesh")->required();
  convert->add_option("output", args->output, "Output mesh (.ply, .obj, .stl, .vtp, .vtk)")->required();
  convert->add_flag("--ascii", args->ascii, "Write ASCII PLY/STL instead of binary");
  convert->callback([&context, args] {
    const auto& [in_path, out_path, ascii] = *args;
    const Mesh m = read_mesh(in_path);
    context.info("read " + std::to_string(m.num_vertices()) + " vertices, " + std::to_string(m.num_faces()) +
                 " faces from " + in_path);
    write_mesh(m, out_path, {ascii});
    record_config(context.run(), out_path);
    context.write_summary(
        {{"input", in_path}, {"output", out_path}, {"vertices", m.num_vertices()}, {"faces", m.num_faces()}});
  });
  add_mesh_tool_commands(*mesh, context);
}

}  // namespace cranio::app
