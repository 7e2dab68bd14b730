// Format dispatch and the validation every reader shares.
#include <cranio/core/assert.h>
#include <cranio/core/atomic_file.h>
#include <cranio/io/mesh_io.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <fstream>
#include <system_error>

#include "io_common.h"

namespace cranio {
namespace fs = std::filesystem;

namespace io {

std::string read_bytes(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, {}, "file not found", "check the path");
  if (fs::is_directory(path, ec)) fail(path, {}, "is a folder, not a mesh file", "name a mesh file inside it");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, {}, "cannot open file", "check its permissions");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(in.tellg());
  in.seekg(0, std::ios::beg);
  if (size == 0) fail(path, {}, "file is empty", "re-export the mesh");
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in) fail(path, {}, "cannot read file", "check that it is not being written to");
  return bytes;
}

void write_bytes(const fs::path& path, std::string_view bytes, const fs::path& target) {
  errno = 0;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw_io_failure("cannot write the file", target.string(), errno ? errno : EIO);
}

MatrixX3i to_faces(const std::vector<int>& flat) {
  MatrixX3i F(static_cast<Eigen::Index>(flat.size() / 3), 3);
  std::copy(flat.begin(), flat.end(), F.data());
  return F;
}

MatrixX3d to_vertices(const std::vector<double>& flat) {
  MatrixX3d V(static_cast<Eigen::Index>(flat.size() / 3), 3);
  std::copy(flat.begin(), flat.end(), V.data());
  return V;
}

}  // namespace io

namespace {

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void validate(const Mesh& mesh, const fs::path& path, const MeshReadOptions& options) {
  if (mesh.V.rows() == 0) io::fail(path, {}, "mesh has no vertices", "check that the file holds a mesh");
  if (mesh.F.rows() == 0 && !options.allow_point_cloud)
    io::fail(path, {}, "mesh has no faces (a point cloud)", "export the surface as a triangle mesh");
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (!mesh.V.row(v).allFinite())
      io::fail(path, "vertex " + std::to_string(v), "coordinate is NaN or infinite", "repair or re-export the mesh");
  const auto n = static_cast<int>(mesh.V.rows());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= n)
        io::fail(path, "face " + std::to_string(f),
                 "vertex index " + std::to_string(mesh.F(f, k)) + " is out of range (mesh has " + std::to_string(n) +
                     " vertices)",
                 "repair or re-export the mesh");
  for (const auto& [name, values] : mesh.arrays)
    CRANIO_ASSERT(values.rows() == mesh.V.rows(), "reader produced an array of the wrong length");
  const Texture& t = mesh.texture;
  if (t.FUV.rows() > 0 && (t.FUV.rows() != mesh.F.rows() || t.FUV.minCoeff() < 0 || t.FUV.maxCoeff() >= t.UV.rows()))
    io::fail(path, "texture", "texture coordinates do not match the faces", "repair or re-export the mesh");
  if (t.UV.rows() > 0 && !t.UV.allFinite())
    io::fail(path, "texture", "a texture coordinate is NaN or infinite", "repair or re-export the mesh");
}

}  // namespace

bool is_mesh_file(const fs::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".ply" || ext == ".obj" || ext == ".stl" || ext == ".off" || ext == ".vtp" || ext == ".vtk";
}

bool is_writable_mesh_file(const fs::path& path) {
  const std::string ext = lower_extension(path);
  return ext == ".ply" || ext == ".obj" || ext == ".stl" || ext == ".vtp" || ext == ".vtk";
}

Mesh read_mesh(const fs::path& path, const MeshReadOptions& options) {
  const std::string ext = lower_extension(path);
  std::error_code ec;
  if (fs::is_directory(path, ec)) io::fail(path, {}, "is a folder, not a mesh file", "name a mesh file inside it");
  Mesh mesh;
  if (ext == ".ply")
    mesh = io::read_ply(path);
  else if (ext == ".obj")
    mesh = io::read_obj(path);
  else if (ext == ".stl")
    mesh = io::read_stl(path);
  else if (ext == ".off")
    mesh = io::read_off(path);
  else if (ext == ".vtp" || ext == ".vtk")
    mesh = io::read_vtk(path);
  else
    io::fail(path, {}, "unknown mesh extension '" + ext + "'", "use .ply, .obj, .stl, .off, .vtp or .vtk");
  validate(mesh, path, options);
  return mesh;
}

void write_mesh(const Mesh& mesh, const fs::path& path, const MeshWriteOptions& options) {
  const std::string ext = lower_extension(path);
  if (!is_writable_mesh_file(path))
    throw InputError("cannot write mesh extension '" + ext + "'", {path.string()},
                     "use .ply, .obj, .stl, .vtp or .vtk");
  CRANIO_ASSERT(mesh.colors.rows() == 0 || mesh.colors.rows() == mesh.V.rows(), "colors must be #V x 3");
  for (const auto& [name, values] : mesh.arrays)
    CRANIO_ASSERT(values.rows() == mesh.V.rows(), "per-vertex arrays must have #V rows");
  CRANIO_ASSERT(mesh.texture.FUV.rows() == 0 || mesh.texture.FUV.rows() == mesh.F.rows(), "FUV must be #F x 3");
  write_atomically(path, [&](const fs::path& tmp) {
    if (ext == ".ply")
      io::write_ply(mesh, tmp, options.ascii, path);
    else if (ext == ".obj")
      io::write_obj(mesh, tmp, path);
    else if (ext == ".stl")
      io::write_stl(mesh, tmp, options.ascii, path);
    else
      io::write_vtk(mesh, tmp, path, options.float_arrays);
  });
}

}  // namespace cranio
