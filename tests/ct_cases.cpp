#include "ct_cases.h"

#include <cranio/core/kd_tree.h>

#include <algorithm>
#include <map>
#include <vector>

namespace cranio::test {

CtRun run_ct_pipeline(const std::string& input, const ReadOptions& read, const HeadMaskOptions& mask,
                      const HeadSurfaceOptions& surface) {
  CtRun r;
  r.read = read_volume(input, read);
  r.mask = head_mask(r.read, mask);
  r.surface = extract_head_surface(r.mask.volume, r.mask.mask, r.mask.lower, surface);
  return r;
}

long long non_manifold_vertices(const Mesh& mesh) {
  // For each vertex, union its incident faces across shared edges; more than
  // one group means the vertex pinches two sheets together.
  std::vector<std::vector<int>> faces_of(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces_of[static_cast<std::size_t>(mesh.F(f, k))].push_back(static_cast<int>(f));
  long long bad = 0;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    const auto& fs = faces_of[static_cast<std::size_t>(v)];
    if (fs.size() < 2) continue;
    std::vector<int> group(fs.size());
    for (std::size_t i = 0; i < fs.size(); ++i) group[i] = static_cast<int>(i);
    auto find = [&](int x) {
      while (group[static_cast<std::size_t>(x)] != x) x = group[static_cast<std::size_t>(x)];
      return x;
    };
    for (std::size_t i = 0; i < fs.size(); ++i)
      for (std::size_t j = i + 1; j < fs.size(); ++j) {
        int shared = 0;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) shared += mesh.F(fs[i], a) == mesh.F(fs[j], b) ? 1 : 0;
        if (shared >= 2) group[static_cast<std::size_t>(find(static_cast<int>(i)))] = find(static_cast<int>(j));
      }
    int roots = 0;
    for (std::size_t i = 0; i < fs.size(); ++i) roots += find(static_cast<int>(i)) == static_cast<int>(i) ? 1 : 0;
    bad += roots > 1 ? 1 : 0;
  }
  return bad;
}

namespace {

double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  // Ericson, Real-Time Collision Detection, 5.1.5.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

}  // namespace

struct SurfaceDistance::Impl {
  const Mesh& mesh;
  KdTree tree;
  std::vector<std::vector<int>> faces_of;
  explicit Impl(const Mesh& m) : mesh(m), tree(m.V), faces_of(static_cast<std::size_t>(m.V.rows())) {
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) faces_of[static_cast<std::size_t>(m.F(f, k))].push_back(static_cast<int>(f));
  }
};

SurfaceDistance::SurfaceDistance(const Mesh& mesh) : impl_(new Impl(mesh)) {}
SurfaceDistance::~SurfaceDistance() {
  delete impl_;
}

double SurfaceDistance::operator()(const Eigen::Vector3d& p) const {
  constexpr std::size_t kCandidates = 8;
  unsigned idx[kCandidates];
  double d2[kCandidates];
  const std::size_t n = impl_->tree.knn(p.data(), kCandidates, idx, d2);
  double best = std::sqrt(d2[0]);
  for (std::size_t i = 0; i < n; ++i)
    for (int f : impl_->faces_of[idx[i]]) {
      const Mesh& m = impl_->mesh;
      best = std::min(best, point_triangle_distance(p, m.V.row(m.F(f, 0)).transpose(), m.V.row(m.F(f, 1)).transpose(),
                                                    m.V.row(m.F(f, 2)).transpose()));
    }
  return best;
}

Eigen::VectorXd face_areas(const Mesh& mesh) {
  Eigen::VectorXd a(mesh.F.rows());
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const Eigen::Vector3d p = mesh.V.row(mesh.F(f, 0)), q = mesh.V.row(mesh.F(f, 1)), r = mesh.V.row(mesh.F(f, 2));
    a(f) = 0.5 * (q - p).cross(r - p).norm();
  }
  return a;
}

}  // namespace cranio::test
