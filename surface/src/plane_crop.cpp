// Cropping by a plane: faces on the kept side stay, faces across the plane
// are cut exactly at it. A cut edge gets one new vertex, shared by both of
// its faces, with its colour and arrays interpolated along the edge; a
// texture gets a new uv per cut edge and side of a seam, interpolated alike.
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "mesh_topology.h"

namespace cranio {

Mesh crop_by_plane(const Mesh& mesh, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  if (!(normal.norm() > 0.0) || !normal.allFinite() || !point.allFinite())
    throw InputError("the crop plane needs a finite point and a non-zero normal", {{}, {}, "crop plane"});
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Index nv = mesh.V.rows();
  Eigen::VectorXd s(nv);  // signed distance (mm) to the plane, kept side >= 0
  for (Eigen::Index i = 0; i < nv; ++i) s(i) = (mesh.V.row(i).transpose() - point).dot(n);

  // New vertices: (a, b, t) with position a + t (b - a).
  std::vector<std::array<double, 3>> cuts;
  std::unordered_map<long long, int> cut_of;
  auto cut = [&](int a, int b) {
    // A vertex on the plane is its own cut: no zero-length edges.
    if (s(a) == 0.0) return a;
    if (s(b) == 0.0) return b;
    if (a > b) std::swap(a, b);
    const long long key = static_cast<long long>(a) << 32 | b;
    auto it = cut_of.find(key);
    if (it != cut_of.end()) return it->second;
    const double t = s(a) / (s(a) - s(b));
    const int id = static_cast<int>(nv + static_cast<Eigen::Index>(cuts.size()));
    cuts.push_back({static_cast<double>(a), static_cast<double>(b), t});
    cut_of.emplace(key, id);
    return id;
  };
  // New uvs: one per cut edge and pair of corner uvs (a seam has two).
  const bool textured = mesh.has_uv();
  std::vector<Eigen::RowVector2d> uv_cuts;
  std::unordered_map<long long, int> uv_cut_of;
  auto uv_cut = [&](int a, int b, int ua, int ub) {
    if (s(a) == 0.0) return ua;
    if (s(b) == 0.0) return ub;
    const long long key = static_cast<long long>(std::min(ua, ub)) << 32 | std::max(ua, ub);
    auto it = uv_cut_of.find(key);
    if (it != uv_cut_of.end()) return it->second;
    const double t = s(a) / (s(a) - s(b));
    const int id = static_cast<int>(mesh.texture.UV.rows() + static_cast<Eigen::Index>(uv_cuts.size()));
    uv_cuts.push_back((1.0 - t) * mesh.texture.UV.row(ua) + t * mesh.texture.UV.row(ub));
    uv_cut_of.emplace(key, id);
    return id;
  };
  std::vector<std::array<int, 3>> faces, face_uvs;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const std::array<int, 3> t{mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    const std::array<int, 3> tu =
        textured ? std::array<int, 3>{mesh.texture.FUV(f, 0), mesh.texture.FUV(f, 1), mesh.texture.FUV(f, 2)}
                 : std::array<int, 3>{0, 0, 0};
    int inside = 0;
    for (int v : t) inside += s(v) >= 0.0;
    if (inside == 3) {
      faces.push_back(t);
      face_uvs.push_back(tu);
    }
    if (inside == 0 || inside == 3) continue;
    // Rotate so that the lone vertex (inside or outside) comes first; the
    // winding is kept.
    int lone = 0;
    for (int k = 0; k < 3; ++k)
      if ((s(t[k]) >= 0.0) == (inside == 1)) lone = k;
    const int a = t[lone], b = t[(lone + 1) % 3], c = t[(lone + 2) % 3];
    const int ua = tu[lone], ub = tu[(lone + 1) % 3], uc = tu[(lone + 2) % 3];
    const int ab = cut(a, b), ac = cut(a, c);
    const int uab = textured ? uv_cut(a, b, ua, ub) : 0, uac = textured ? uv_cut(a, c, ua, uc) : 0;
    auto add = [&faces, &face_uvs](std::array<int, 3> v, std::array<int, 3> u) {
      if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) return;
      faces.push_back(v);
      face_uvs.push_back(u);
    };
    if (inside == 1) {
      add({a, ab, ac}, {ua, uab, uac});
    } else {
      add({ab, b, c}, {uab, ub, uc});
      add({ab, c, ac}, {uab, uc, uac});
    }
  }
  Mesh full = mesh;
  const auto nc = static_cast<Eigen::Index>(cuts.size());
  full.V.conservativeResize(nv + nc, 3);
  if (mesh.has_colors()) full.colors.conservativeResize(nv + nc, 3);
  for (auto& [name, a] : full.arrays)
    if (a.rows() == nv) a.conservativeResize(nv + nc, a.cols());
  for (Eigen::Index k = 0; k < nc; ++k) {
    const auto [af, bf, t] = cuts[static_cast<std::size_t>(k)];
    const auto a = static_cast<Eigen::Index>(af), b = static_cast<Eigen::Index>(bf);
    full.V.row(nv + k) = (1.0 - t) * mesh.V.row(a) + t * mesh.V.row(b);
    if (mesh.has_colors())
      full.colors.row(nv + k) = ((1.0 - t) * mesh.colors.row(a).cast<double>() + t * mesh.colors.row(b).cast<double>())
                                    .array()
                                    .round()
                                    .cast<std::uint8_t>();
    for (auto& [name, arr] : full.arrays)
      if (arr.rows() == nv + nc) {
        const Eigen::MatrixXd& src = mesh.arrays.at(name);
        arr.row(nv + k) = (1.0 - t) * src.row(a) + t * src.row(b);
      }
  }
  full.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t f = 0; f < faces.size(); ++f)
    full.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  if (textured) {
    const Eigen::Index nu = mesh.texture.UV.rows();
    full.texture.UV.conservativeResize(nu + static_cast<Eigen::Index>(uv_cuts.size()), 2);
    for (std::size_t k = 0; k < uv_cuts.size(); ++k)
      full.texture.UV.row(nu + static_cast<Eigen::Index>(k)) = uv_cuts[k];
    full.texture.FUV.resize(full.F.rows(), 3);
    for (std::size_t f = 0; f < face_uvs.size(); ++f)
      full.texture.FUV.row(static_cast<Eigen::Index>(f)) << face_uvs[f][0], face_uvs[f][1], face_uvs[f][2];
  }
  return surface_detail::submesh(full, std::vector<char>(faces.size(), 1));
}

}  // namespace cranio
