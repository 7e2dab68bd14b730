// Whether a triangle soup is already a clean, consistently oriented 2-manifold
// (mesh_topology.h). The checks are conservative: anything CGAL's repairs
// might change (duplicate points, near-zero-area faces, edges used by more
// than two faces or twice in one direction, duplicate faces, pinched
// vertices) makes the answer "no", and cleanup_mesh then runs CGAL.
#include <algorithm>
#include <numeric>

#include "mesh_topology.h"
#include "parallel_sort.h"

namespace cranio::surface_detail {
namespace {

// A face whose area is zero or within rounding of it (relative to its edges).
bool near_degenerate(const MatrixX3d& V, const MatrixX3i& F, Eigen::Index f, double relative_area2) {
  const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  const Eigen::Vector3d u = (b - a).transpose(), w = (c - a).transpose();
  return u.cross(w).squaredNorm() <= relative_area2 * u.squaredNorm() * w.squaredNorm();
}

bool has_duplicate_points(const MatrixX3d& V) {
  std::vector<int> order(static_cast<std::size_t>(V.rows()));
  std::iota(order.begin(), order.end(), 0);
  const auto less = [&](int i, int j) {
    for (int k = 0; k < 3; ++k)
      if (V(i, k) != V(j, k)) return V(i, k) < V(j, k);
    return false;
  };
  parallel_sort(order, less);  // only neighbours are compared after: any order of equals will do
  for (std::size_t i = 1; i < order.size(); ++i)
    if (!less(order[i - 1], order[i])) return true;
  return false;
}

}  // namespace

bool is_clean_manifold(const MatrixX3d& V, const MatrixX3i& F, const std::vector<char>& usable,
                       std::vector<std::array<int, 3>>& neighbours, double relative_area2) {
  const auto nf = static_cast<std::size_t>(F.rows());
  bool degenerate = false;
#pragma omp parallel for reduction(|| : degenerate) schedule(static)
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    degenerate = degenerate || (usable[static_cast<std::size_t>(f)] && near_degenerate(V, F, f, relative_area2));
  if (degenerate || has_duplicate_points(V)) return false;

  const auto edges = sorted_edge_uses(F, &usable);
  neighbours.assign(nf, {-1, -1, -1});
  UnionFind corners(3 * nf);  // corners joined across the edges at their vertex
  const auto vertex = [&](int corner) { return F(corner / 3, corner % 3); };
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i > 2) return false;  // non-manifold edge
    if (j - i == 2) {
      const int h = edges[i].second, t = edges[i + 1].second;  // corner k: edge k -> k+1
      const int h_next = 3 * (h / 3) + (h % 3 + 1) % 3, t_next = 3 * (t / 3) + (t % 3 + 1) % 3;
      if (vertex(h) != vertex(t_next)) return false;  // both faces run the edge the same way
      neighbours[static_cast<std::size_t>(h / 3)][static_cast<std::size_t>(h % 3)] = t / 3;
      neighbours[static_cast<std::size_t>(t / 3)][static_cast<std::size_t>(t % 3)] = h / 3;
      corners.unite(h, t_next);
      corners.unite(h_next, t);
    }
    i = j;
  }
  // Two triangles sharing two edges share all three vertices: a duplicate.
  for (const auto& nb : neighbours)
    if ((nb[0] >= 0 && (nb[0] == nb[1] || nb[0] == nb[2])) || (nb[1] >= 0 && nb[1] == nb[2])) return false;
  // Each vertex's faces must form one fan: one corner set per vertex.
  std::vector<int> fan(static_cast<std::size_t>(V.rows()), -1);
  for (std::size_t f = 0; f < nf; ++f) {
    if (!usable[f]) continue;
    for (int k = 0; k < 3; ++k) {
      const int c = static_cast<int>(3 * f) + k;
      int& seen = fan[static_cast<std::size_t>(vertex(c))];
      const int root = corners.find(c);
      if (seen < 0) seen = root;
      if (seen != root) return false;  // a pinched vertex
    }
  }
  return true;
}

}  // namespace cranio::surface_detail
