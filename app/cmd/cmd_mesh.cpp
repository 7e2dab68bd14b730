// `cranio mesh info` and `cranio mesh convert`.
#include <cranio/core.h>

#include <cstdio>
#include <memory>
#include <sstream>

#include "commands.h"

namespace cranio::app {

nlohmann::json mesh_info_json(const MeshInfo& info) {
  nlohmann::json j;
  j["vertices"] = info.vertices;
  j["faces"] = info.faces;
  j["components"] = info.components;
  j["boundary_edges"] = info.boundary_edges;
  j["non_manifold_edges"] = info.non_manifold_edges;
  j["degenerate_faces"] = info.degenerate_faces;
  j["isolated_vertices"] = info.isolated_vertices;
  j["inconsistent_edges"] = info.inconsistent_edges;
  j["edges"] = info.edges;
  j["closed"] = info.closed();
  j["area_mm2"] = info.area_mm2;
  j["volume_mm3"] = info.volume_mm3 ? nlohmann::json(*info.volume_mm3) : nlohmann::json(nullptr);
  j["mean_edge_length_mm"] = info.mean_edge_length_mm;
  j["bbox"] = {{"min", {info.bbox_min.x(), info.bbox_min.y(), info.bbox_min.z()}},
               {"max", {info.bbox_max.x(), info.bbox_max.y(), info.bbox_max.z()}}};
  return j;
}

std::string mesh_info_text(const MeshInfo& info) {
  std::ostringstream s;
  s.precision(6);
  const Eigen::Vector3d ext = info.bbox_max - info.bbox_min;
  s << "  vertices            " << info.vertices << "\n"
    << "  faces               " << info.faces << "\n"
    << "  components          " << info.components << "\n"
    << "  boundary edges      " << info.boundary_edges << "\n"
    << "  non-manifold edges  " << info.non_manifold_edges << "\n"
    << "  degenerate faces    " << info.degenerate_faces << "\n"
    << "  isolated vertices   " << info.isolated_vertices << "\n"
    << "  inconsistent edges  " << info.inconsistent_edges << "\n"
    << "  area                " << info.area_mm2 << " mm^2\n"
    << "  volume              " << (info.volume_mm3 ? std::to_string(*info.volume_mm3) + " mm^3" : "- (open mesh)")
    << "\n"
    << "  bounding box        [" << info.bbox_min.x() << ", " << info.bbox_min.y() << ", " << info.bbox_min.z()
    << "] .. [" << info.bbox_max.x() << ", " << info.bbox_max.y() << ", " << info.bbox_max.z() << "] mm\n"
    << "  extent              " << ext.x() << " x " << ext.y() << " x " << ext.z() << " mm\n"
    << "  mean edge length    " << info.mean_edge_length_mm << " mm\n";
  return s.str();
}

void add_mesh_commands(CLI::App& app, Context& context) {
  auto* mesh = app.add_subcommand("mesh", "Inspect and convert meshes");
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
    context.record_config(out_path);
    context.write_summary(
        {{"input", in_path}, {"output", out_path}, {"vertices", m.num_vertices()}, {"faces", m.num_faces()}});
  });
}

}  // namespace cranio::app
