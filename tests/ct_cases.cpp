#include "ct_cases.h"

#include <cranio/core/closest_point.h>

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

struct SurfaceDistance::Impl {
  ClosestPoint closest;
  explicit Impl(const Mesh& m) : closest(m, 8) {}
};

SurfaceDistance::SurfaceDistance(const Mesh& mesh) : impl_(new Impl(mesh)) {}
SurfaceDistance::~SurfaceDistance() {
  delete impl_;
}

double SurfaceDistance::operator()(const Eigen::Vector3d& p) const {
  return (impl_->closest(p) - p).norm();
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
