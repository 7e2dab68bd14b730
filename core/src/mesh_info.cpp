#include <cranio/core/mesh_info.h>

#include <algorithm>
#include <numeric>
#include <vector>

namespace cranio {
namespace {

// Union-find over vertex indices with path halving.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(Eigen::Index n) : parent(static_cast<std::size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      auto& p = parent[static_cast<std::size_t>(x)];
      p = parent[static_cast<std::size_t>(p)];
      x = p;
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

double triangle_area(const Mesh& m, Eigen::Index f) {
  const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

}  // namespace

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) area += triangle_area(mesh, f);
  return area;
}

double signed_volume(const Mesh& mesh) {
  // Divergence theorem: sum of signed tetrahedra against the centroid,
  // which keeps rounding small for meshes far from the origin.
  const Eigen::Vector3d o = mesh.V.rows() ? Eigen::Vector3d(mesh.V.colwise().mean()) : Eigen::Vector3d::Zero();
  double six_v = 0.0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d a = Eigen::Vector3d(mesh.V.row(mesh.F(f, 0))) - o;
    const Eigen::Vector3d b = Eigen::Vector3d(mesh.V.row(mesh.F(f, 1))) - o;
    const Eigen::Vector3d c = Eigen::Vector3d(mesh.V.row(mesh.F(f, 2))) - o;
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

MeshInfo mesh_info(const Mesh& mesh, const MeshInfoOptions& options) {
  MeshInfo info;
  info.vertices = mesh.V.rows();
  info.faces = mesh.F.rows();
  if (info.vertices > 0) {
    info.bbox_min = mesh.V.colwise().minCoeff().transpose();
    info.bbox_max = mesh.V.colwise().maxCoeff().transpose();
  }

  // Half-edges as one sortable 64-bit key: (min << 33) | (max << 1) | forward,
  // where forward means the face runs min -> max. Sorting brings the copies
  // of each undirected edge together. O(F log F), no hash maps.
  std::vector<std::uint64_t> half;
  half.reserve(static_cast<std::size_t>(3 * info.faces));
  std::vector<char> used(static_cast<std::size_t>(info.vertices), 0);
  DisjointSets sets(info.vertices);
  double edge_sum = 0.0;
  for (Eigen::Index f = 0; f < info.faces; ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      used[static_cast<std::size_t>(a)] = 1;
      sets.unite(a, b);
      if (a == b) continue;
      const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
      half.push_back((lo << 33) | (hi << 1) | static_cast<std::uint64_t>(a < b));
      edge_sum += (mesh.V.row(a) - mesh.V.row(b)).norm();
    }
  }
  std::sort(half.begin(), half.end());
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && (half[j] >> 1) == (half[i] >> 1)) ++j;
    const std::size_t n = j - i;
    ++info.edges;
    if (n == 1) ++info.boundary_edges;
    if (n >= 3) ++info.non_manifold_edges;
    if (n == 2 && (half[i] & 1) == (half[i + 1] & 1)) ++info.inconsistent_edges;
    i = j;
  }
  info.mean_edge_length_mm = half.empty() ? 0.0 : edge_sum / static_cast<double>(half.size());

  std::vector<char> root_seen(static_cast<std::size_t>(info.vertices), 0);
  for (Eigen::Index v = 0; v < info.vertices; ++v) {
    if (!used[static_cast<std::size_t>(v)]) {
      ++info.isolated_vertices;
      continue;
    }
    const int r = sets.find(static_cast<int>(v));
    if (!root_seen[static_cast<std::size_t>(r)]) {
      root_seen[static_cast<std::size_t>(r)] = 1;
      ++info.components;
    }
  }

  const double area_eps = options.relative_area_eps * info.mean_edge_length_mm * info.mean_edge_length_mm;
  for (Eigen::Index f = 0; f < info.faces; ++f) {
    const double a = triangle_area(mesh, f);
    info.area_mm2 += a;
    const bool repeated = mesh.F(f, 0) == mesh.F(f, 1) || mesh.F(f, 1) == mesh.F(f, 2) || mesh.F(f, 0) == mesh.F(f, 2);
    if (repeated || a <= area_eps) ++info.degenerate_faces;
  }
  if (info.closed() && info.inconsistent_edges == 0) info.volume_mm3 = std::abs(signed_volume(mesh));
  return info;
}

}  // namespace cranio
