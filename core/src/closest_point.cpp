#include <cranio/core/closest_point.h>

#include <algorithm>
#include <cstdint>

namespace cranio {
namespace {

// Where on the triangle the closest point lies.
enum class Region { Face, A, B, C, AB, AC, BC };

struct TrianglePoint {
  Eigen::Vector3d point;
  Region region;
};

TrianglePoint on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  // Voronoi regions of the vertices, then the edges, then the face.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, Region::A};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, Region::B};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + d1 / (d1 - d3) * ab, Region::AB};
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, Region::C};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + d2 / (d2 - d6) * ac, Region::AC};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return {b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b), Region::BC};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), Region::Face};
}

std::vector<int> vertices_in_faces(const Mesh& m) {
  std::vector<char> in(static_cast<std::size_t>(m.V.rows()), 0);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) in[static_cast<std::size_t>(m.F(f, k))] = 1;
  std::vector<int> out;
  for (std::size_t v = 0; v < in.size(); ++v)
    if (in[v]) out.push_back(static_cast<int>(v));
  if (out.empty())  // no faces: the vertices are all there is
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) out.push_back(static_cast<int>(v));
  return out;
}

MatrixX3d rows_of(const MatrixX3d& V, const std::vector<int>& rows) {
  MatrixX3d out(static_cast<Eigen::Index>(rows.size()), 3);
  for (std::size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = V.row(rows[i]);
  return out;
}

std::uint64_t edge_key(int u, int v) {
  return (static_cast<std::uint64_t>(std::min(u, v)) << 32) | static_cast<std::uint32_t>(std::max(u, v));
}

}  // namespace

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  return on_triangle(p, a, b, c).point;
}

ClosestPoint::ClosestPoint(const Mesh& mesh, std::size_t candidates)
    : mesh_(mesh),
      used_(vertices_in_faces(mesh)),
      used_points_(rows_of(mesh.V, used_)),
      tree_(used_points_),
      face_start_(static_cast<std::size_t>(mesh.V.rows()) + 1, 0),
      faces_(static_cast<std::size_t>(mesh.F.size())),
      candidates_(std::max<std::size_t>(1, candidates)) {
  for (Eigen::Index i = 0; i < mesh.F.size(); ++i) ++face_start_[static_cast<std::size_t>(mesh.F.data()[i]) + 1];
  for (std::size_t v = 1; v < face_start_.size(); ++v) face_start_[v] += face_start_[v - 1];
  std::vector<int> fill(face_start_.begin(), face_start_.end() - 1);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)  // ascending face order per vertex
    for (int k = 0; k < 3; ++k)
      faces_[static_cast<std::size_t>(fill[static_cast<std::size_t>(mesh.F(f, k))]++)] = static_cast<int>(f);
  // Boundary edges: used by one face only. Sorting the edge keys and
  // counting runs is several times faster than hash sets here (it was most
  // of the construction, which the atlas's second pass repeats per member).
  std::vector<std::uint64_t> keys;
  keys.reserve(static_cast<std::size_t>(mesh.F.size()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) keys.push_back(edge_key(mesh.F(f, k), mesh.F(f, (k + 1) % 3)));
  std::sort(keys.begin(), keys.end());
  boundary_vertex_.assign(static_cast<std::size_t>(mesh.V.rows()), 0);
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i + 1;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (j - i == 1) {
      boundary_edges_.push_back(keys[i]);  // ascending
      boundary_vertex_[keys[i] >> 32] = 1;
      boundary_vertex_[keys[i] & 0xffffffffu] = 1;
    }
    i = j;
  }
}

bool ClosestPoint::on_boundary(int f, int region) const {
  const auto r = static_cast<Region>(region);
  const int a = mesh_.F(f, 0), b = mesh_.F(f, 1), c = mesh_.F(f, 2);
  switch (r) {
    case Region::Face:
      return false;
    case Region::A:
      return boundary_vertex_[static_cast<std::size_t>(a)] != 0;
    case Region::B:
      return boundary_vertex_[static_cast<std::size_t>(b)] != 0;
    case Region::C:
      return boundary_vertex_[static_cast<std::size_t>(c)] != 0;
    case Region::AB:
      return std::binary_search(boundary_edges_.begin(), boundary_edges_.end(), edge_key(a, b));
    case Region::AC:
      return std::binary_search(boundary_edges_.begin(), boundary_edges_.end(), edge_key(a, c));
    case Region::BC:
      return std::binary_search(boundary_edges_.begin(), boundary_edges_.end(), edge_key(b, c));
  }
  return false;
}

ClosestPoint::Hit ClosestPoint::nearest(const Eigen::Vector3d& p) const {
  // Stack buffers for the usual few candidates: this runs millions of times
  // per registration.
  constexpr std::size_t kStack = 16;
  unsigned idx_stack[kStack];
  double d2_stack[kStack];
  std::vector<unsigned> idx_heap;
  std::vector<double> d2_heap;
  unsigned* idx = idx_stack;
  double* d2 = d2_stack;
  if (candidates_ > kStack) {
    idx_heap.resize(candidates_);
    d2_heap.resize(candidates_);
    idx = idx_heap.data();
    d2 = d2_heap.data();
  }
  const std::size_t n = tree_.knn(p.data(), candidates_, idx, d2);
  for (std::size_t i = 0; i < n; ++i) idx[i] = static_cast<unsigned>(used_[idx[i]]);
  Hit best{mesh_.V.row(idx[0]).transpose(), -1, boundary_vertex_[idx[0]] != 0};
  double best_d2 = d2[0];
  Region best_region = Region::A;
  // Neighbouring candidates share faces: each face is tested once, in the
  // order first met (so ties resolve as without the check).
  constexpr std::size_t kSeen = 64;
  int seen[kSeen];
  std::size_t n_seen = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int j = face_start_[idx[i]]; j < face_start_[idx[i] + 1]; ++j) {
      const int f = faces_[static_cast<std::size_t>(j)];
      if (std::find(seen, seen + n_seen, f) != seen + n_seen) continue;
      if (n_seen < kSeen) seen[n_seen++] = f;
      const TrianglePoint q =
          on_triangle(p, mesh_.V.row(mesh_.F(f, 0)).transpose(), mesh_.V.row(mesh_.F(f, 1)).transpose(),
                      mesh_.V.row(mesh_.F(f, 2)).transpose());
      const double e = (q.point - p).squaredNorm();
      if (e < best_d2) {
        best_d2 = e;
        best.point = q.point;
        best.face = f;
        best_region = q.region;
      }
    }
  if (best.face >= 0) best.on_boundary = on_boundary(best.face, static_cast<int>(best_region));
  return best;
}

Eigen::Vector3d ClosestPoint::operator()(const Eigen::Vector3d& p) const {
  return nearest(p).point;
}

}  // namespace cranio
