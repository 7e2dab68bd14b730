// Point-set normals by local PCA: CPD gets points, not meshes, and the
// sliding penalty only needs the tangent plane, not its orientation.
#include "point_normals.h"

#include <cranio/core/kd_tree.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <vector>

namespace cranio::reg {

MatrixX3d point_normals(const MatrixX3d& P, int neighbours) {
  const KdTree tree(P);
  const auto k = static_cast<std::size_t>(std::clamp<Eigen::Index>(neighbours, 3, P.rows()));
  MatrixX3d N(P.rows(), 3);
#pragma omp parallel
  {
    std::vector<unsigned> idx(k);
    std::vector<double> d2(k);
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const std::size_t found = tree.knn(P.row(i).data(), k, idx.data(), d2.data());
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < found; ++j) mean += P.row(idx[j]).transpose();
      mean /= static_cast<double>(found);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (std::size_t j = 0; j < found; ++j) {
        const Eigen::Vector3d d = P.row(idx[j]).transpose() - mean;
        cov += d * d.transpose();
      }
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      N.row(i) = eig.eigenvectors().col(0).transpose();  // smallest eigenvalue first
    }
  }
  return N;
}

}  // namespace cranio::reg
