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
  add_units_option(info, context);
  info->callback([&context, info_path] {
    const MeshInfoRun r = run_mesh_info(*info_path, context.run());
    std::printf("%s\n%s", info_path->c_str(), mesh_info_text(r.info).c_str());
    context.write_summary(r);
  });

  auto* convert =
      mesh->add_subcommand("convert", "Convert a mesh between formats, keeping arrays, colours and textures");
  auto rq = std::make_shared<MeshToolRequest>();
  convert->add_option("input", rq->input, "Input mesh")->required();
  convert
      ->add_option("output", rq->output,
                   "Output mesh (.ply, .obj, .stl, .vtp, .vtk); a textured .obj gets its .mtl and image beside it")
      ->required();
  convert->add_flag("--ascii", rq->ascii, "Write ASCII PLY/STL instead of binary");
  convert->add_option("--texture", rq->texture_image,
                      "PNG or JPEG image for the input's texture coordinates (a VTK file's TCoords)");
  add_units_option(convert, context);
  convert->callback([&context, rq] {
    const MeshToolRun r = run_mesh_convert(*rq, context.run());
    std::printf("%s", mesh_convert_text(r).c_str());
    context.write_summary(r);
  });
  add_mesh_tool_commands(*mesh, context);
}

}  // namespace cranio::app
