// Wavefront OBJ. Geometry keeps one vertex per `v` line, whatever its uv
// and normal indices (v/vt/vn), so 3dMD-style textured meshes whose uv
// indices differ from vertex indices load with their true vertex count.
// Groups and objects (`g`, `o`: 3dMD's pods) all go into the one surface.
// A texture (`mtllib` + `usemtl` + `map_Kd`) becomes per-vertex colour.
#include <cranio/core/atomic_file.h>

#include "io_common.h"
#include "obj_texture.h"

#include <algorithm>
#include <array>

namespace cranio::io {
namespace fs = std::filesystem;

Mesh read_obj(const fs::path& path) {
  const std::string bytes = read_bytes(path);
  LineReader lines(bytes);
  std::string_view line;
  std::vector<double> xyz;
  std::vector<int> faces, poly, poly_uv;
  std::vector<std::uint8_t> rgb;
  bool any_color = false;
  ObjTexture texture;
  int material = 0;
  while (lines.next(line)) {
    Tokens t(line);
    std::string_view word;
    if (!t.next(word) || word.front() == '#') continue;
    const auto where = [&] { return "line " + std::to_string(lines.line_number()); };
    if (word == "v") {
      double p[6];
      int n = 0;
      std::string_view tok;
      while (n < 6 && t.next(tok)) {
        if (!parse_double(tok, p[n])) fail(path, where(), "cannot parse vertex coordinate '" + std::string(tok) + "'");
        ++n;
      }
      if (n < 3) fail(path, where(), "vertex has fewer than 3 coordinates");
      xyz.insert(xyz.end(), p, p + 3);
      // Common extension: "v x y z r g b" with colours in [0, 1].
      if (n == 6) any_color = true;
      for (int c = 0; c < 3; ++c)
        rgb.push_back(n == 6 ? static_cast<std::uint8_t>(std::clamp(std::lround(p[3 + c] * 255.0), 0L, 255L)) : 255);
    } else if (word == "vt") {
      std::array<double, 2> uv{0.0, 0.0};
      std::string_view tok;
      for (double& c : uv)
        if (!t.next(tok) || !parse_double(tok, c) || !std::isfinite(c))
          fail(path, where(), "malformed texture coordinate");
      texture.uv.push_back(uv);
    } else if (word == "mtllib" || word == "usemtl") {
      std::string name(t.rest());
      while (!name.empty() && (name.front() == ' ' || name.front() == '\t')) name.erase(0, 1);
      if (word == "mtllib") {
        texture.mtllibs.push_back(name);
      } else {
        auto it = std::find(texture.materials.begin(), texture.materials.end(), name);
        material = static_cast<int>(it - texture.materials.begin());
        if (it == texture.materials.end()) texture.materials.push_back(name);
      }
    } else if (word == "f") {
      poly.clear();
      poly_uv.clear();
      std::string_view tok;
      const long long nv = static_cast<long long>(xyz.size() / 3);
      const long long nt = static_cast<long long>(texture.uv.size());
      while (t.next(tok)) {
        const std::size_t slash = tok.find('/');
        const std::string_view vpart = tok.substr(0, slash);
        int corner_uv = -1;
        if (slash != std::string_view::npos && !texture.mtllibs.empty()) {
          const std::string_view tpart = tok.substr(slash + 1, tok.find('/', slash + 1) - slash - 1);
          long long ti = 0;
          if (!tpart.empty() && parse_long(tpart, ti) && ti != 0) {
            const long long tz = ti > 0 ? ti - 1 : nt + ti;
            if (tz < 0 || tz >= nt) fail(path, where(), "texture index " + std::to_string(ti) + " is out of range");
            corner_uv = static_cast<int>(tz);
            long long vi = 0;
            if (parse_long(vpart, vi) && vi != 0)
              texture.corners.push_back({static_cast<int>(vi > 0 ? vi - 1 : nv + vi), static_cast<int>(tz), material});
          }
        }
        poly_uv.push_back(corner_uv);
        long long idx = 0;
        if (!parse_long(vpart, idx) || idx == 0) fail(path, where(), "malformed face index '" + std::string(tok) + "'");
        // 1-based; negative counts back from the latest vertex.
        const long long zero_based = idx > 0 ? idx - 1 : nv + idx;
        if (zero_based < 0 || zero_based > 2147483647LL)
          fail(path, where(), "face index " + std::to_string(idx) + " is out of range");
        poly.push_back(static_cast<int>(zero_based));
      }
      if (poly.size() < 3) fail(path, where(), "face has fewer than 3 vertices");
      add_polygon(poly, faces);
      add_polygon(poly_uv, texture.face_uv);
      texture.face_material.insert(texture.face_material.end(), poly.size() - 2, material);
    }
    // vt, vn, g, o, s, usemtl, mtllib, l: not needed for geometry.
  }
  Mesh mesh;
  mesh.V = to_vertices(xyz);
  mesh.F = to_faces(faces);
  if (!texture.corners.empty()) {
    for (const auto& c : texture.corners)
      if (c.vertex < 0 || c.vertex >= mesh.V.rows()) fail(path, "face", "face index out of range");
    TextureResult sampled = sample_obj_texture(path, texture, mesh.V.rows());
    mesh.colors = std::move(sampled.colors);
    mesh.texture = std::move(sampled.texture);
  }
  // Vertex colours of the file win over colours sampled from its texture.
  if (any_color) {
    mesh.colors.resize(mesh.V.rows(), 3);
    std::copy(rgb.begin(), rgb.end(), mesh.colors.data());
  }
  return mesh;
}

// The material and the image beside the OBJ, named after it (never after
// the input's files, which may name the patient).
void write_obj_material(const Mesh& mesh, const fs::path& target) {
  const std::string stem = target.stem().string();
  const fs::path image = target.parent_path() / (stem + mesh.texture.image_extension);
  write_atomically(image, [&](const fs::path& tmp) { write_bytes(tmp, mesh.texture.image, image); });
  const std::string mtl =
      "# written by cranio\nnewmtl texture\nKa 1 1 1\nKd 1 1 1\nmap_Kd " + image.filename().string() + "\n";
  const fs::path mtl_path = target.parent_path() / (stem + ".mtl");
  write_atomically(mtl_path, [&](const fs::path& tmp) { write_bytes(tmp, mtl, mtl_path); });
}

void write_obj(const Mesh& mesh, const fs::path& tmp, const fs::path& target) {
  std::string out = "# written by cranio, units mm, frame " + frame_name(mesh.frame) + "\n";
  const bool textured = mesh.has_texture();
  if (textured) {
    write_obj_material(mesh, target);
    out += "mtllib " + target.stem().string() + ".mtl\nusemtl texture\n";
  }
  out.reserve(static_cast<std::size_t>(mesh.V.rows()) * 60 + static_cast<std::size_t>(mesh.F.rows()) * 24);
  const bool colors = mesh.has_colors();
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    out += 'v';
    for (int c = 0; c < 3; ++c) {
      out += ' ';
      append_double(out, mesh.V(v, c));
    }
    if (colors)
      for (int c = 0; c < 3; ++c) {
        out += ' ';
        append_double(out, mesh.colors(v, c) / 255.0);
      }
    out += '\n';
  }
  if (textured)
    for (Eigen::Index t = 0; t < mesh.texture.UV.rows(); ++t) {
      out += "vt ";
      append_double(out, mesh.texture.UV(t, 0));
      out += ' ';
      append_double(out, mesh.texture.UV(t, 1));
      out += '\n';
    }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    out += 'f';
    for (int c = 0; c < 3; ++c) {
      out += ' ';
      append_int(out, mesh.F(f, c) + 1);
      if (textured) {
        out += '/';
        append_int(out, mesh.texture.FUV(f, c) + 1);
      }
    }
    out += '\n';
  }
  write_bytes(tmp, out, target);
}

}  // namespace cranio::io
