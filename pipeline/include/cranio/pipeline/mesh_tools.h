// Mesh tools (`cranio mesh ...`).
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/input_frame.h>

namespace cranio {

// ---------------------------------------------------------------------------
// Mesh tools (`cranio mesh clean|fill-holes|decimate|smooth|outer-shell|crop|
// transform`): one operation each, with the settings of its section
// ([cleanup], [fill_holes], [decimation], [smoothing], [outer_shell]) and
// the command's flags applied. Colours and per-vertex arrays are kept where
// they still hold (docs/mesh-tools.md). Outputs are written atomically.

struct MeshToolRequest {
  std::string input;
  std::filesystem::path output;
  bool ascii = false;                   // PLY and STL output as text
  std::filesystem::path texture_image;  // --texture: a PNG or JPEG for the input's texture coordinates
};
struct MeshToolRun {
  Mesh mesh;                     // as written
  std::string operation;         // "clean", "fill_holes", ...
  std::string input, output;     // as the request named them (for the text; the summary has no paths)
  MeshInfo in, out;              // the input's and the output's measures, mm
  nlohmann::json report;         // the operation's own report (what it changed), from its stage's Report struct
  std::string texture = "none";  // "none", "kept", or why it was baked into the colours
  UnitsResult units;             // what the input was read in
};
// {"operation", "in": {...}, "out": {...}, "report": {...}, "texture", "input_units"}.
void to_json(nlohmann::json& j, const MeshToolRun& r);
// "clean in.ply: 1200 -> 1180 vertices, ... -> out.ply" and the report's lines.
std::string mesh_tool_text(const MeshToolRun& r);
// `cranio mesh convert`'s line: counts and what became of the texture.
std::string mesh_convert_text(const MeshToolRun& r);
// Textures: kept by the tools that keep the faces (convert, transform,
// crop, clean, smooth, outer-shell), written as OUT.mtl and OUT.png|jpg
// beside an OBJ output; the others, and other formats, keep the texture
// baked into the vertex colours and say so (docs/mesh-tools.md).
// `cranio mesh info`: the file's measures in mm ([input] units applied).
struct MeshInfoRun {
  std::string file;  // as given
  MeshInfo info;
  UnitsResult units;
};
// mesh_info_json plus "file" and "input_units".
void to_json(nlohmann::json& j, const MeshInfoRun& r);
MeshInfoRun run_mesh_info(const std::string& input, const Run& run);
// `cranio mesh convert`: the input in mm (--units), in another format.
MeshToolRun run_mesh_convert(const MeshToolRequest& request, const Run& run);
// Gives `mesh` (with texture coordinates) the image file `image` (PNG or JPEG).
void attach_texture_image(Mesh& mesh, const std::filesystem::path& image);
bool is_obj(const std::filesystem::path& path);
MeshToolRun run_mesh_clean(const MeshToolRequest& request, const Run& run);
MeshToolRun run_mesh_fill_holes(const MeshToolRequest& request, const Run& run);
// [decimation] target_vertices or target_faces (one of them > 0).
MeshToolRun run_mesh_decimate(const MeshToolRequest& request, const Run& run);
MeshToolRun run_mesh_smooth(const MeshToolRequest& request, const Run& run);
MeshToolRun run_mesh_outer_shell(const MeshToolRequest& request, const Run& run);

// The part above a plane: given as a point and a normal (the kept side is
// the one the normal points to), or fitted through landmarks (least
// squares; `names` empty: all of the file's), its normal then turned
// towards the file's +z (superior in LPS and RAS), or away with keep_below.
struct MeshCropRequest {
  MeshToolRequest io;
  std::optional<Eigen::Vector3d> point, normal;
  std::string landmarks;
  std::vector<std::string> names;
  bool keep_below = false;
};
MeshToolRun run_mesh_crop(const MeshCropRequest& request, const Run& run);

// A 4x4 affine matrix (16 numbers, row-major, inline or in a file), or any
// frame --input-frame accepts (code, landmarks:FILE, auto): the mesh is then
// written in LPS. Normals arrays turn with the mesh; a mirror flips faces.
struct MeshTransformRequest {
  MeshToolRequest io;
  std::string matrix;
  FrameRequest frame;  // used when matrix is empty
};
MeshToolRun run_mesh_transform(const MeshTransformRequest& request, const Run& run);

}  // namespace cranio
