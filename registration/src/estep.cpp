// The CPD E-step (Myronenko & Song 2010, eq. 7): posteriors
//   P_mn = exp(-|x_n - T(y_m)|^2 / 2s2) / (sum_k exp(-|x_n - T(y_k)|^2 / 2s2) + c)
// reduced to the sufficient statistics the M-step needs.
#include "estep.h"

#include "radius_grid.h"

#include <omp.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace cranio::reg {

double outlier_constant(double sigma2, double w, Eigen::Index M, Eigen::Index N) {
  return std::pow(2.0 * std::numbers::pi * sigma2, 1.5) * w / (1.0 - w) * static_cast<double>(M) /
         static_cast<double>(N);
}

namespace {
// Buffers that Eigen's vectorised exp and sums run over are aligned to its
// packet size: with a malloc-aligned buffer the first elements of a span go
// through the scalar path or not depending on the heap address, and the
// scalar and packet exp differ in the last bit, so results changed with
// the command line's length. Aligned, they depend on the data alone.
using AlignedDoubles = std::vector<double, Eigen::aligned_allocator<double>>;

double finish_nll(double sum_log_den, double sigma2, Eigen::Index N) {
  return -sum_log_den + 1.5 * static_cast<double>(N) * std::log(sigma2);
}
}  // namespace

EStep estep_dense(const MatrixX3d& X, const MatrixX3d& TY, double sigma2, double w) {
  const Eigen::Index M = TY.rows(), N = X.rows();
  const double c = outlier_constant(sigma2, w, M, N);
  const double k = -0.5 / sigma2;
  // Structure of arrays so that the inner loop vectorises.
  const Eigen::VectorXd yx = TY.col(0), yy = TY.col(1), yz = TY.col(2);
  const int threads = omp_get_max_threads();
  // Per thread: M x 4 (P1, then PX's three columns), each column contiguous
  // so that the accumulation vectorises.
  std::vector<Eigen::MatrixXd> acc(static_cast<std::size_t>(threads));
  EStep out;
  out.Pt1.resize(N);
  double sum_log = 0.0;
#pragma omp parallel num_threads(threads)
  {
    const int tid = omp_get_thread_num();
    Eigen::MatrixXd& a = acc[static_cast<std::size_t>(tid)];
    a.setZero(M, 4);
    AlignedDoubles e(static_cast<std::size_t>(M));
    const double* px = yx.data();
    const double* py = yy.data();
    const double* pz = yz.data();
    double* pe = e.data();
#pragma omp for schedule(static) reduction(+ : sum_log)
    for (Eigen::Index n = 0; n < N; ++n) {
      const double x0 = X(n, 0), x1 = X(n, 1), x2 = X(n, 2);
      // Two plain loops vectorise where one fused loop did not.
#pragma omp simd
      for (Eigen::Index m = 0; m < M; ++m) {
        const double d0 = x0 - px[m], d1 = x1 - py[m], d2 = x2 - pz[m];
        pe[m] = k * (d0 * d0 + d1 * d1 + d2 * d2);
      }
      // Eigen's packet exp (AVX2) keeps this the only costly line.
      Eigen::Map<Eigen::ArrayXd> ea(pe, M);
      ea = ea.exp();
      const double s = ea.sum();
      const double den = s + c;
      out.Pt1(n) = s / den;
      sum_log += std::log(den);
      const double inv = 1.0 / den;
      double *p1 = a.col(0).data(), *q0 = a.col(1).data(), *q1 = a.col(2).data(), *q2 = a.col(3).data();
#pragma omp simd
      for (Eigen::Index m = 0; m < M; ++m) {
        const double p = pe[m] * inv;
        p1[m] += p;
        q0[m] += p * x0;
        q1[m] += p * x1;
        q2[m] += p * x2;
      }
    }
  }
  // Inside another parallel region the team can be smaller than asked for:
  // unused slots stay empty.
  Eigen::MatrixXd total = acc[0];
  for (std::size_t t = 1; t < acc.size(); ++t)
    if (acc[t].size() > 0) total += acc[t];
  out.P1 = total.col(0);
  out.PX = total.rightCols(3);
  out.Np = out.P1.sum();
  out.nll = finish_nll(sum_log, sigma2, N);
  out.pairs = static_cast<long long>(N) * M;
  return out;
}

namespace {

// Gaussian terms of one thread, grouped by moving point m.
struct PairList {
  std::vector<unsigned> m, start;  // start[i] .. start[i+1] are the pairs of m[i]
  std::vector<unsigned> n;
  AlignedDoubles g;
};

// Finds all (m, n) with exp(-d^2/2s2) >= truncation; den_n accumulates in
// per-thread arrays. Returns the denominators including c.
Eigen::VectorXd gather_pairs(const MatrixX3d& X, const KdTree& tree_x, const MatrixX3d& TY, double sigma2, double c,
                             double truncation, double expected_pairs, bool use_grid, std::vector<PairList>& lists) {
  const Eigen::Index M = TY.rows(), N = X.rows();
  const double k = -0.5 / sigma2;
  const double r2 = 2.0 * sigma2 * std::log(1.0 / truncation);
  const int threads = omp_get_max_threads();
  std::unique_ptr<RadiusGrid> grid;
  if (use_grid) grid = std::make_unique<RadiusGrid>(X, std::sqrt(r2));
  lists.assign(static_cast<std::size_t>(threads), {});
  std::vector<Eigen::VectorXd> den_t(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads)
  {
    const int tid = omp_get_thread_num();
    PairList& L = lists[static_cast<std::size_t>(tid)];
    // Growing these vectors dominated the profile; size them from the
    // expected neighbour count (plus slack) instead.
    const int team = omp_get_num_threads();  // fewer than asked for when nested
    const auto expected = static_cast<std::size_t>(1.25 * expected_pairs / team) + 1024;
    L.n.reserve(expected);
    L.g.reserve(expected);
    L.m.reserve(static_cast<std::size_t>(M / team + 16));
    L.start.reserve(static_cast<std::size_t>(M / team + 17));
    Eigen::VectorXd& den = den_t[static_cast<std::size_t>(tid)];
    den.setZero(N);
    std::vector<std::pair<unsigned, double>> found;
    // Static chunks: each thread sums its denominators over the same points
    // in the same order every run, so a registration is reproducible to the
    // bit (dynamic scheduling changed the sums' order from run to run).
#pragma omp for schedule(static, 256)
    for (Eigen::Index m = 0; m < M; ++m) {
      const double q[3] = {TY(m, 0), TY(m, 1), TY(m, 2)};
      L.m.push_back(static_cast<unsigned>(m));
      const std::size_t first = L.n.size();
      L.start.push_back(static_cast<unsigned>(first));
      auto add = [&](unsigned n, double d2) {
        L.n.push_back(n);
        L.g.push_back(k * d2);
      };
      if (grid) {
        grid->for_each(q, add);
      } else {
        tree_x.radius(q, r2, found);
        for (const auto& [n, d2] : found) add(n, d2);
      }
      // Batch exponential (vectorised), then scatter into the denominators.
      Eigen::Map<Eigen::ArrayXd> g(L.g.data() + first, static_cast<Eigen::Index>(L.n.size() - first));
      g = g.exp();
      for (std::size_t j = first; j < L.n.size(); ++j) den(L.n[j]) += L.g[j];
    }
    L.start.push_back(static_cast<unsigned>(L.n.size()));
  }
  Eigen::VectorXd den = Eigen::VectorXd::Constant(N, c);
  for (const auto& d : den_t)
    if (d.size() > 0) den += d;  // empty: a slot of a smaller (nested) team
  return den;
}

}  // namespace

EStep estep_truncated(const MatrixX3d& X, const KdTree& tree_x, const MatrixX3d& TY, double sigma2, double w,
                      double truncation, double expected_pairs, bool grid) {
  const Eigen::Index M = TY.rows(), N = X.rows();
  const double c = outlier_constant(sigma2, w, M, N);
  std::vector<PairList> lists;
  const Eigen::VectorXd den = gather_pairs(X, tree_x, TY, sigma2, c, truncation, expected_pairs, grid, lists);
  EStep out;
  out.Pt1 = (den.array() - c) / den.array();
  out.nll = finish_nll(den.array().log().sum(), sigma2, N);
  out.P1.setZero(M);
  out.PX.setZero(M, 3);
  const Eigen::VectorXd inv_den = den.cwiseInverse();
  long long pairs = 0;
  for (const auto& L : lists) pairs += static_cast<long long>(L.n.size());
    // Each m belongs to exactly one thread's list, so rows of P1/PX are
    // written without races.
#pragma omp parallel for schedule(static) num_threads(static_cast <int>(lists.size()))
  for (std::size_t t = 0; t < lists.size(); ++t) {
    const PairList& L = lists[t];
    for (std::size_t i = 0; i < L.m.size(); ++i) {
      const unsigned m = L.m[i];
      double p1 = 0, s0 = 0, s1 = 0, s2 = 0;
      for (unsigned j = L.start[i]; j < L.start[i + 1]; ++j) {
        const unsigned n = L.n[j];
        const double p = L.g[j] * inv_den(n);
        p1 += p;
        s0 += p * X(n, 0);
        s1 += p * X(n, 1);
        s2 += p * X(n, 2);
      }
      out.P1(m) = p1;
      out.PX.row(m) << s0, s1, s2;
    }
  }
  out.Np = out.P1.sum();
  out.pairs = pairs;
  return out;
}

MatrixX3d posterior_means(const MatrixX3d& X, const KdTree& tree_x, const MatrixX3d& TY, double sigma2, double w,
                          double truncation) {
  const Eigen::Index M = TY.rows(), N = X.rows();
  const double c = outlier_constant(sigma2, w, M, N);
  std::vector<PairList> lists;
  gather_pairs(X, tree_x, TY, sigma2, c, truncation, 64.0 * static_cast<double>(M), false, lists);
  // Normalising by sum_m P_mn cancels den_n: the mean is sum g TY / sum g.
  MatrixX3d num = MatrixX3d::Zero(N, 3);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(N);
  for (const auto& L : lists)
    for (std::size_t i = 0; i < L.m.size(); ++i)
      for (unsigned j = L.start[i]; j < L.start[i + 1]; ++j) {
        num.row(L.n[j]) += L.g[j] * TY.row(L.m[i]);
        mass(L.n[j]) += L.g[j];
      }
  MatrixX3d out = X;
  for (Eigen::Index n = 0; n < N; ++n)
    if (mass(n) > 0) out.row(n) = num.row(n) / mass(n);
  return out;
}

}  // namespace cranio::reg
