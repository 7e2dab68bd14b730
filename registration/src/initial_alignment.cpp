// Principal-axes pre-alignment. The eigenvectors of each set's covariance
// give its axes up to sign; of the four proper rotations that match them,
// the one with the smallest mean nearest-neighbour distance wins.
#include "initial_alignment.h"

#include <cranio/core/kd_tree.h>
#include <cranio/core/mesh_info.h>

namespace cranio::reg {
namespace {

double mean_nn_distance(const KdTree& tree, const MatrixX3d& Q, Eigen::Index stride) {
  double sum = 0.0;
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < Q.rows(); i += stride, ++n) {
    const double q[3] = {Q(i, 0), Q(i, 1), Q(i, 2)};
    sum += std::sqrt(tree.nearest(q).second);
  }
  return sum / static_cast<double>(std::max<Eigen::Index>(n, 1));
}

}  // namespace

RigidParams initial_alignment(const MatrixX3d& Y, const MatrixX3d& X, InitialAlignment mode) {
  RigidParams p;
  if (mode != InitialAlignment::PrincipalAxes) return p;
  const Eigen::Matrix3d ax = principal_axes(X), ay = principal_axes(Y);
  const KdTree tree(X);
  const Eigen::Index stride = std::max<Eigen::Index>(1, Y.rows() / 2000);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& signs :
       {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, -1, 1), Eigen::Vector3d(-1, 1, -1), Eigen::Vector3d(1, -1, -1)}) {
    RigidParams cand;
    cand.R = ax * signs.asDiagonal() * ay.transpose();
    const double d = mean_nn_distance(tree, cand.apply(Y), stride);
    if (d < best) {
      best = d;
      p = cand;
    }
  }
  return p;
}

}  // namespace cranio::reg
