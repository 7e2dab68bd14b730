// Principal axes of a point set (the eigenvectors of its covariance).
#include <cranio/core/mesh_info.h>

#include <Eigen/Eigenvalues>

namespace cranio {

Eigen::Matrix3d principal_axes(const MatrixX3d& points, Eigen::Vector3d* centroid) {
  const Eigen::Vector3d c = points.colwise().mean().transpose();
  if (centroid != nullptr) *centroid = c;
  const MatrixX3d X = points.rowwise() - c.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(X.transpose() * X / static_cast<double>(points.rows()));
  // Eigen sorts eigenvalues ascending; the axes go largest variance first.
  Eigen::Matrix3d axes;
  for (int k = 0; k < 3; ++k) axes.col(k) = es.eigenvectors().col(2 - k);
  if (axes.determinant() < 0) axes.col(2) *= -1.0;
  return axes;
}

}  // namespace cranio
