#include "mesh_topology.h"

#include <algorithm>

#include "parallel_sort.h"

namespace cranio::surface_detail {

std::vector<std::pair<long long, int>> sorted_edge_uses(const MatrixX3i& F, const std::vector<char>* usable) {
  const auto nf = static_cast<std::size_t>(F.rows());
  std::vector<std::pair<long long, int>> edges;
  edges.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (usable != nullptr && !(*usable)[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const long long a = F(static_cast<Eigen::Index>(f), k), b = F(static_cast<Eigen::Index>(f), (k + 1) % 3);
      edges.emplace_back(std::min(a, b) << 32 | std::max(a, b), static_cast<int>(3 * f) + k);
    }
  }
  parallel_sort(edges);  // total order: the keys hold the unique use index
  return edges;
}

std::vector<std::array<int, 3>> face_neighbours(const MatrixX3i& F) {
  const auto nf = static_cast<std::size_t>(F.rows());
  const auto edges = sorted_edge_uses(F, nullptr);
  std::vector<std::array<int, 3>> nb(nf, {-1, -1, -1});
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    // Link consecutive faces of the run (a ring on non-manifold edges).
    if (j - i >= 2)
      for (std::size_t k = i; k < j; ++k) {
        const int here = edges[k].second, there = edges[k + 1 < j ? k + 1 : i].second;
        nb[static_cast<std::size_t>(here / 3)][static_cast<std::size_t>(here % 3)] = there / 3;
      }
    i = j;
  }
  return nb;
}

std::vector<int> face_components(const std::vector<std::array<int, 3>>& nb, const std::vector<char>& keep, int& count) {
  const std::size_t nf = nb.size();
  UnionFind uf(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!keep[f]) continue;
    for (int g : nb[f])
      if (g >= 0 && keep[static_cast<std::size_t>(g)]) uf.unite(static_cast<int>(f), g);
  }
  std::vector<int> label(nf, -1), root_label(nf, -1);
  count = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    if (!keep[f]) continue;
    const auto root = static_cast<std::size_t>(uf.find(static_cast<int>(f)));
    if (root_label[root] < 0) root_label[root] = count++;
    label[f] = root_label[root];
  }
  return label;
}

Mesh submesh(const Mesh& mesh, const std::vector<char>& keep) {
  std::vector<int> remap(static_cast<std::size_t>(mesh.V.rows()), -1);
  Eigen::Index nf = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) nf += keep[static_cast<std::size_t>(f)] ? 1 : 0;
  Mesh out;
  out.frame = mesh.frame;
  out.F.resize(nf, 3);
  // Kept vertices keep their order.
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (keep[static_cast<std::size_t>(f)])
      for (int k = 0; k < 3; ++k) remap[static_cast<std::size_t>(mesh.F(f, k))] = 0;
  int nv = 0;
  for (int& m : remap)
    if (m == 0) m = nv++;
  Eigen::Index row = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (!keep[static_cast<std::size_t>(f)]) continue;
    for (int k = 0; k < 3; ++k) out.F(row, k) = remap[static_cast<std::size_t>(mesh.F(f, k))];
    ++row;
  }
  out.V.resize(nv, 3);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (remap[static_cast<std::size_t>(v)] >= 0) out.V.row(remap[static_cast<std::size_t>(v)]) = mesh.V.row(v);
  // Colours and per-vertex arrays follow their vertices.
  if (mesh.has_colors()) out.colors.resize(nv, 3);
  for (const auto& [name, a] : mesh.arrays)
    if (a.rows() == mesh.V.rows()) out.arrays[name].resize(nv, a.cols());
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const int m = remap[static_cast<std::size_t>(v)];
    if (m < 0) continue;
    if (mesh.has_colors()) out.colors.row(m) = mesh.colors.row(v);
    for (const auto& [name, a] : mesh.arrays)
      if (a.rows() == mesh.V.rows()) out.arrays[name].row(m) = a.row(v);
  }
  // The texture: the kept faces' corners, the same UV table.
  if (mesh.has_uv()) {
    out.texture = mesh.texture;
    out.texture.FUV.resize(nf, 3);
    Eigen::Index kept = 0;
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
      if (keep[static_cast<std::size_t>(f)]) out.texture.FUV.row(kept++) = mesh.texture.FUV.row(f);
  }
  return out;
}

}  // namespace cranio::surface_detail
