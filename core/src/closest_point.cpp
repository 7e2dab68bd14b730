#include <cranio/core/closest_point.h>

#include <algorithm>

namespace cranio {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  // Voronoi regions of the vertices, then the edges, then the face.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

ClosestPoint::ClosestPoint(const Mesh& mesh, std::size_t candidates)
    : mesh_(mesh),
      tree_(mesh.V),
      faces_of_(static_cast<std::size_t>(mesh.V.rows())),
      candidates_(std::max<std::size_t>(1, candidates)) {
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces_of_[static_cast<std::size_t>(mesh.F(f, k))].push_back(static_cast<int>(f));
}

Eigen::Vector3d ClosestPoint::operator()(const Eigen::Vector3d& p) const {
  std::vector<unsigned> idx(candidates_);
  std::vector<double> d2(candidates_);
  const std::size_t n = tree_.knn(p.data(), candidates_, idx.data(), d2.data());
  Eigen::Vector3d best = mesh_.V.row(idx[0]).transpose();
  double best_d2 = d2[0];
  for (std::size_t i = 0; i < n; ++i)
    for (int f : faces_of_[idx[i]]) {
      const Eigen::Vector3d q =
          closest_point_on_triangle(p, mesh_.V.row(mesh_.F(f, 0)).transpose(), mesh_.V.row(mesh_.F(f, 1)).transpose(),
                                    mesh_.V.row(mesh_.F(f, 2)).transpose());
      const double e = (q - p).squaredNorm();
      if (e < best_d2) {
        best_d2 = e;
        best = q;
      }
    }
  return best;
}

}  // namespace cranio
