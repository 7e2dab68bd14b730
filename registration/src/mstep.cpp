// CPD M-steps: closed-form updates of the transform and sigma^2 from the
// E-step's sufficient statistics.
#include "mstep.h"
#include <cstdio>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <vector>

#include <omp.h>

namespace cranio::reg {

namespace {
// Weighted means and centred sets shared by rigid and affine updates.
struct Centred {
  Eigen::Vector3d mu_x, mu_y;
  MatrixX3d Yc;         // Y - mu_y
  Eigen::Matrix3d A;    // (PX)^T Yc = Xc^T P^T Yc
  double x_term = 0.0;  // sum_n Pt1_n |x_n - mu_x|^2
};

Centred centre(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y) {
  Centred c;
  c.mu_x = X.transpose() * e.Pt1 / e.Np;
  c.mu_y = Y.transpose() * e.P1 / e.Np;
  c.Yc = Y.rowwise() - c.mu_y.transpose();
  c.A = e.PX.transpose() * c.Yc;
  c.x_term = (e.Pt1.array() * (X.rowwise() - c.mu_x.transpose()).rowwise().squaredNorm().array()).sum();
  return c;
}
}  // namespace

double mstep_rigid(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, bool estimate_scale, RigidParams& p) {
  const Centred c = centre(e, X, Y);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(c.A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  p.R = svd.matrixU() * D * svd.matrixV().transpose();
  const double trAR = (c.A.transpose() * p.R).trace();
  const double y_term = (e.P1.array() * c.Yc.rowwise().squaredNorm().array()).sum();
  p.s = estimate_scale ? trAR / y_term : 1.0;
  p.t = c.mu_x - p.s * (p.R * c.mu_y);
  const double sigma2 = (c.x_term - 2.0 * p.s * trAR + p.s * p.s * y_term) / (3.0 * e.Np);
  return sigma2;
}

double mstep_affine(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, AffineParams& p) {
  const Centred c = centre(e, X, Y);
  const Eigen::Matrix3d YPY = c.Yc.transpose() * (c.Yc.array().colwise() * e.P1.array()).matrix();
  p.B = c.A * YPY.inverse();
  p.t = c.mu_x - p.B * c.mu_y;
  return (c.x_term - (c.A * p.B.transpose()).trace()) / (3.0 * e.Np);
}

namespace {
// Lower triangle of B^T B (K x K) for a tall B (M x K) that is never formed:
// `fill(begin, n, block)` writes rows begin .. begin+n of B into `block`
// (n x K). Each thread sums symmetric rank-k updates over its own cache-sized
// row blocks: half the work of a general product, which Eigen would not split
// over threads for a symmetric result, and no M x K temporary (128 MB at
// 80k x 200, whose page faults cost as much as the product). The solvers read only
// the lower triangle. `fill` also gets its thread (< omp_get_max_threads()),
// for other sums over the same rows in the same pass.
template <class Fill>
Eigen::MatrixXd gram_lower(Eigen::Index M, Eigen::Index K, Fill&& fill) {
  constexpr Eigen::Index kBlock = 512;
  const int threads = std::max(1, std::min<int>(omp_get_max_threads(), static_cast<int>(M / kBlock) + 1));
  std::vector<Eigen::MatrixXd> part(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
  {
    // The team, not the request: nested in another region it may be 1.
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    const Eigen::Index begin = M * t / team, end = M * (t + 1) / team;
    Eigen::MatrixXd& g = part[static_cast<std::size_t>(t)];
    g.setZero(K, K);
    Eigen::MatrixXd block(kBlock, K);
    for (Eigen::Index b = begin; b < end; b += kBlock) {
      const Eigen::Index n = std::min(kBlock, end - b);
      fill(b, n, block, t);
      g.selfadjointView<Eigen::Lower>().rankUpdate(block.topRows(n).transpose());
    }
  }
  for (std::size_t t = 1; t < part.size(); ++t)
    if (part[t].size() > 0) part[0] += part[t];
  return part[0];
}
}  // namespace

MatrixX3d deformed(const NonrigidModel& model, const MatrixX3d& Y, const Eigen::MatrixX3d& C) {
  // Y + G C in one pass over G per row block. Eigen's product into a
  // row-major result packs all of G first and took twice as long.
  const Eigen::Index M = Y.rows(), K = model.G.cols();
  constexpr Eigen::Index kBlock = 256;
  MatrixX3d out(M, 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index b = 0; b < M; b += kBlock) {
    const Eigen::Index n = std::min(kBlock, M - b);
    Eigen::Matrix<double, kBlock, 3> acc = Eigen::Matrix<double, kBlock, 3>::Zero();
    for (Eigen::Index k = 0; k < K; ++k) {
      const double* g = model.G.col(k).data() + b;
      const double c0 = C(k, 0), c1 = C(k, 1), c2 = C(k, 2);
      for (Eigen::Index m = 0; m < n; ++m) {
        acc(m, 0) += g[m] * c0;
        acc(m, 1) += g[m] * c1;
        acc(m, 2) += g[m] * c2;
      }
    }
    out.middleRows(b, n) = Y.middleRows(b, n) + acc.topRows(n);
  }
  return out;
}

void set_moments(NonrigidModel& model, const MatrixX3d& Y) {
  const Eigen::Index K = model.G.cols();
  model.moments.resize(K, 4);
  model.moments.col(0) = model.G.transpose() * Eigen::VectorXd::Ones(Y.rows());
  const Eigen::RowVector3d mean = Y.colwise().mean();
  for (int j = 0; j < 3; ++j) model.moments.col(j + 1) = model.G.transpose() * (Y.col(j).array() - mean(j)).matrix();
}

void set_tangent(NonrigidModel& model, const MatrixX3d& normals) {
  // Block (i, j) of sum_m (I - n n^T) (x) G_m^T G_m is G^T diag(d_ij - n_i n_j) G.
  // With unit normals (point_normals' eigenvectors) 1 - n_i^2 = n_j^2 + n_k^2,
  // and n_i n_j = ((n_i + n_j)^2 - n_i^2 - n_j^2) / 2: six Gram matrices with
  // non-negative weights, each a symmetric rank-k update (3 K^2 M multiply-adds
  // against 5 K^2 M for the Gram of [diag(n_0) G, diag(n_1) G, diag(n_2) G]
  // and G^T G, which took 0.6 s at 80 000 points).
  const Eigen::Index M = model.G.rows(), K = model.G.cols();
  auto weighted = [&](const Eigen::ArrayXd& w) {
    const Eigen::ArrayXd r = w.sqrt();
    return gram_lower(M, K, [&](Eigen::Index b, Eigen::Index n, Eigen::MatrixXd& block, int) {
      block.topRows(n) = model.G.middleRows(b, n).array().colwise() * r.segment(b, n);
    });
  };
  Eigen::MatrixXd D[3];
  for (int i = 0; i < 3; ++i) D[i] = weighted(normals.col(i).array().square());
  model.tangent.setZero(3 * K, 3 * K);
  for (int i = 0; i < 3; ++i) {
    model.tangent.block(i * K, i * K, K, K) = D[(i + 1) % 3] + D[(i + 2) % 3];
    for (int j = 0; j < i; ++j) {
      // Block (i, j), i > j, lies wholly below the diagonal: stored in full.
      const Eigen::MatrixXd E = weighted((normals.col(i) + normals.col(j)).array().square());
      const Eigen::MatrixXd off = -0.5 * (E - D[i] - D[j]);
      model.tangent.block(i * K, j * K, K, K) = off.selfadjointView<Eigen::Lower>();
    }
  }
}

double tangential_energy(const NonrigidModel& model, const Eigen::MatrixX3d& C) {
  const Eigen::Map<const Eigen::VectorXd> c(C.data(), C.size());
  return c.dot(model.tangent.selfadjointView<Eigen::Lower>() * c);
}

namespace {
// Projects C (K x 3) onto the similarity-free fields in the metric of the
// M-step's quadratic form A (the constrained minimiser, by Lagrange
// multipliers): vec C <- vec C - A^-1 D (D^T A^-1 D)^-1 D^T vec C, where the
// columns of D (3K x n) are the held moments of the field G C:
//   sum_m v_m (3), sum_m (y_m - mean) x v_m (3), sum_m (y_m - mean) . v_m (1).
template <class Solve>
void hold_moments(const NonrigidModel& model, Solve&& solve, Eigen::MatrixX3d& C) {
  const Eigen::Index K = C.rows();
  const int n = model.held_moments;
  const Eigen::MatrixXd& m = model.moments;
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(3 * K, n);
  auto put = [&](int c, int block, int which, double sign) { D.block(block * K, c, K, 1) += sign * m.col(which); };
  for (int j = 0; j < 3; ++j) put(j, j, 0, 1.0);  // translation
  for (int a = 0; a < 3; ++a) {                   // rotation about axis a
    const int b = (a + 1) % 3, c = (a + 2) % 3;   // (y x v)_a = y_b v_c - y_c v_b
    put(3 + a, c, 1 + b, 1.0);
    put(3 + a, b, 1 + c, -1.0);
  }
  if (n > 6)
    for (int j = 0; j < 3; ++j) put(6, j, 1 + j, 1.0);  // scale
  const Eigen::MatrixXd AD = solve(D);
  Eigen::Map<Eigen::VectorXd> c(C.data(), 3 * K);
  const Eigen::VectorXd mult = (D.transpose() * AD).ldlt().solve(D.transpose() * c);
  c -= AD * mult;
}
}  // namespace

namespace {
// Solves with the lower triangle of a symmetric positive definite matrix by
// Cholesky; LDLT when rounding makes Cholesky fail (a pivot <= 0).
class SpdSolver {
 public:
  explicit SpdSolver(const Eigen::MatrixXd& A) : llt_(A) {
    if (llt_.info() != Eigen::Success) ldlt_.compute(A);
  }
  template <class Rhs>
  [[nodiscard]] Eigen::MatrixXd solve(const Rhs& b) const {
    return llt_.info() == Eigen::Success ? Eigen::MatrixXd(llt_.solve(b)) : Eigen::MatrixXd(ldlt_.solve(b));
  }

 private:
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};
}  // namespace

double mstep_nonrigid(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, const NonrigidModel& model, double lambda,
                      double sigma2, Eigen::MatrixX3d& C, MatrixX3d* TY_out) {
  // Minimise sum_mn P_mn |x_n - y_m - G_m C|^2 / 2s2 + lambda/2 tr(C^T Gkk C):
  //   (G^T dP1 G + lambda s2 Gkk) C = G^T (PX - dP1 Y).
  // With the sliding penalty the three columns couple through the normals:
  //   (I3 (x) lhs + mu T) vec C = vec rhs, T = model.tangent.
  const Eigen::Index K = model.G.cols();
  const Eigen::ArrayXd sqrtP1 = e.P1.array().sqrt();
  // The right side G^T (PX - dP1 Y) in the Gram's pass over G: G is M x K
  // (128 MB at 80k x 200) and a second pass read it again from memory.
  const Eigen::MatrixX3d W = e.PX - (Y.array().colwise() * e.P1.array()).matrix();
  std::vector<Eigen::MatrixX3d> rhs_part(static_cast<std::size_t>(omp_get_max_threads()), Eigen::MatrixX3d::Zero(K, 3));
  Eigen::MatrixXd lhs =
      gram_lower(model.G.rows(), K, [&](Eigen::Index b, Eigen::Index n, Eigen::MatrixXd& block, int t) {
        Eigen::MatrixX3d& r = rhs_part[static_cast<std::size_t>(t)];
        for (Eigen::Index k = 0; k < K; ++k) {
          const auto g = model.G.col(k).segment(b, n);
          block.col(k).head(n) = g.array() * sqrtP1.segment(b, n);
          for (int j = 0; j < 3; ++j) r(k, j) += g.dot(W.col(j).segment(b, n));
        }
      });
  Eigen::MatrixXd rhs = rhs_part[0];
  for (std::size_t t = 1; t < rhs_part.size(); ++t) rhs += rhs_part[t];
  lhs.noalias() += lambda * sigma2 * model.Gkk;
  // A little diagonal loading: smooth kernels make Gkk nearly singular.
  lhs.diagonal().array() += 1e-10 * lhs.diagonal().mean() + 1e-300;
  if (model.sliding > 0) {
    Eigen::MatrixXd big = model.sliding * model.tangent;
    for (int j = 0; j < 3; ++j) big.block(j * K, j * K, K, K) += lhs;
    // Cholesky (blocked in Eigen) rather than LDLT (unblocked): 5 ms against
    // 21 ms for this 600 x 600 system, which was most of the M-step at 8k.
    // The system is positive definite (diagonal loading above).
    const SpdSolver solver(big);
    Eigen::Map<Eigen::VectorXd>(C.data(), 3 * K) = solver.solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), 3 * K));
    if (model.held_moments > 0)
      hold_moments(
          model, [&](const Eigen::MatrixXd& D) { return solver.solve(D); }, C);
  } else {
    const SpdSolver solver(lhs);
    C = solver.solve(rhs);
    // Block-diagonal system: solve each column block of D separately.
    auto solve = [&](const Eigen::MatrixXd& D) {
      Eigen::MatrixXd out(D.rows(), D.cols());
      for (int j = 0; j < 3; ++j) out.middleRows(j * K, K) = solver.solve(D.middleRows(j * K, K));
      return out;
    };
    if (model.held_moments > 0) hold_moments(model, solve, C);
  }
  const MatrixX3d TY = deformed(model, Y, C);
  const double x_term = (e.Pt1.array() * X.rowwise().squaredNorm().array()).sum();
  const double cross = (e.PX.array() * TY.array()).sum();
  const double y_term = (e.P1.array() * TY.rowwise().squaredNorm().array()).sum();
  if (TY_out) *TY_out = TY;
  return (x_term - 2.0 * cross + y_term) / (3.0 * e.Np);
}

Eigen::MatrixXd gaussian_kernel(const MatrixX3d& A, const MatrixX3d& B, double beta) {
  Eigen::MatrixXd G(A.rows(), B.rows());
  const double k = -0.5 / (beta * beta);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < B.rows(); ++j) G(i, j) = std::exp(k * (A.row(i) - B.row(j)).squaredNorm());
  return G;
}

}  // namespace cranio::reg
