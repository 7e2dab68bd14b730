// Private: the CPD E-step, exact-dense and truncated (KD-tree or grid radius search).
#pragma once

#include <cranio/core/mesh.h>

#include <cranio/core/kd_tree.h>

namespace cranio::reg {

// Sufficient statistics of the posterior P (M x N, P_mn = P(m | x_n)):
//   P1 = P 1 (M), Pt1 = P^T 1 (N), PX = P X (M x 3), Np = 1^T P 1,
//   nll = sum_n log(den_n) - N D/2 log sigma2 with the sign flipped, i.e. the
//   negative log-likelihood up to a constant (Myronenko's L).
struct EStep {
  Eigen::VectorXd P1, Pt1;
  MatrixX3d PX;
  double Np = 0.0;
  double nll = 0.0;
  long long pairs = 0;  // Gaussian terms evaluated
};

// Outlier constant c = (2 pi sigma2)^(D/2) w/(1-w) M/N.
double outlier_constant(double sigma2, double w, Eigen::Index M, Eigen::Index N);

// Exact E-step over all N x M pairs.
EStep estep_dense(const MatrixX3d& X, const MatrixX3d& TY, double sigma2, double w);

// Drops terms exp(-d^2 / 2 sigma2) < truncation, found by radius search in
// `tree_x` (built over X), or in a uniform grid over X built here when
// `grid` is set (faster once each point has dozens of neighbours). Memory
// O((N + M) k) for k neighbours per point. `expected_pairs` sizes the
// buffers (an estimate is enough).
EStep estep_truncated(const MatrixX3d& X, const KdTree& tree_x, const MatrixX3d& TY, double sigma2, double w,
                      double truncation, double expected_pairs, bool grid = false);

// Posterior-weighted moved point for each x_n: sum_m P_mn TY_m / sum_m P_mn
// (N x 3); rows with no mass keep x_n.
MatrixX3d posterior_means(const MatrixX3d& X, const KdTree& tree_x, const MatrixX3d& TY, double sigma2, double w,
                          double truncation);

}  // namespace cranio::reg
