// Reading and writing meshes in the formats users bring.
//
//   format          read                                write
//   .ply            ASCII, binary LE/BE; extra vertex    binary LE (double xyz),
//                   properties -> arrays; RGB -> colors  RGB and arrays
//   .obj            v / v/vt / v/vt/vn / v//vn faces;    yes; a texture as
//                   uv indices may differ (3dMD);        OUT.mtl + OUT.png|jpg
//                   groups (pods) merged into one        beside OUT.obj
//                   surface; a map_Kd texture is
//                   sampled to per-vertex RGB colors
//                   and kept (one PNG/JPEG image)
//   .stl            ASCII and binary; corners merged     binary (float32)
//   .off            yes                                 -
//   .vtp / .vtk     point-data arrays kept; TCoords     with arrays, RGB,
//                   as the texture's UVs                 per-vertex TCoords
//
// Polygons are fan-triangulated on the way in. Every reader validates:
// NaN/Inf coordinates, face indices out of range, truncated data, empty
// meshes, and unknown extensions all throw InputError naming the file and
// the offending element. Writers are atomic: the file appears complete or
// not at all.
#pragma once

#include <cranio/core/mesh.h>

#include <filesystem>
#include <string>

namespace cranio {

struct MeshReadOptions {
  // Accept a file that has vertices but no faces (a point cloud).
  bool allow_point_cloud = false;
};

struct MeshWriteOptions {
  bool ascii = false;  // PLY and STL: write text instead of binary
  // VTP and VTK: per-vertex arrays as 32-bit floats (7 significant digits)
  // instead of doubles; the vertex positions stay double.
  bool float_arrays = false;
};

Mesh read_mesh(const std::filesystem::path& path, const MeshReadOptions& options = {});
void write_mesh(const Mesh& mesh, const std::filesystem::path& path, const MeshWriteOptions& options = {});
// An OFF mesh held in memory (meshes compiled into the program); `name`
// stands for the file in error messages.
Mesh read_off_text(const std::string& text, const std::string& name);

// The texture image sampled bilinearly at the face corners and averaged per
// vertex (#V x 3); empty when the mesh has no texture or its image cannot
// be decoded.
MatrixX3u8 texture_colors(const Mesh& mesh);

// True when the extension (case-insensitive) is one read_mesh understands.
bool is_mesh_file(const std::filesystem::path& path);
// True when the extension (case-insensitive) is one write_mesh writes.
bool is_writable_mesh_file(const std::filesystem::path& path);

// Process-wide: VTK's global warning display (every stage that uses VTK:
// mesh I/O, renderings). The app sets it once at start; readers report
// problems through their errors either way.
void set_vtk_warnings(bool enabled);

}  // namespace cranio
