// Private: what read_obj collects for texture colour, and the sampling.
#pragma once

#include <cranio/core/mesh.h>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace cranio::io {

struct ObjTexture {
  struct Corner {
    int vertex = 0;    // 0-based vertex index
    int uv = -1;       // 0-based `vt` index, -1 when the corner has none
    int material = 0;  // index into materials
  };
  std::vector<std::array<double, 2>> uv;   // `vt` u v
  std::vector<std::string> materials{""};  // `usemtl` names in order of use; 0: none
  std::vector<std::string> mtllibs;        // `mtllib` files, relative to the OBJ
  std::vector<Corner> corners;
  // Per triangle (after fan triangulation): the `vt` index of each corner
  // (-1: none) and the material.
  std::vector<int> face_uv;
  std::vector<int> face_material;
};

struct TextureResult {
  MatrixX3u8 colors;  // #V x 3, empty when no texture could be sampled
  long long textured_vertices = 0;
  // The texture itself, kept when one image covers every face and every
  // corner has a uv; empty otherwise (the colours still hold it).
  Texture texture;
};

// Vertices no textured face touches are black. A missing material file or
// image gives no colours (the geometry still loads).
TextureResult sample_obj_texture(const std::filesystem::path& obj, const ObjTexture& texture, Eigen::Index vertices);

}  // namespace cranio::io
