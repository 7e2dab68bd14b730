// Curvature by jet fitting (after Cazals & Pouget 2005): in a local frame
// whose z axis is the vertex normal, fit a height field
//   z = sum_{i+j<=d} c_ij x^i y^j
// to the neighbouring vertices by weighted least squares, then take the
// curvatures of the fitted graph at the vertex. Averaging over ~100
// neighbours makes it robust to the vertex noise that ruins one-ring
// estimates on scan meshes.
#include <cranio/core/error.h>
#include <cranio/core/kd_tree.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <vector>

#include "surface_internal.h"

namespace cranio::surface_detail {
namespace {

// Monomials x^i y^j with i + j <= degree, in a fixed order; index 0 is 1,
// 1 is x, 2 is y, 3 is x^2, 4 is xy, 5 is y^2.
int monomial_count(int degree) {
  return (degree + 1) * (degree + 2) / 2;
}

// Powers by repeated products: std::pow with an integer exponent was a
// third of a full-resolution comparison's time.
constexpr int kMaxDegree = 4;
void monomials(double x, double y, int degree, double* out) {
  std::array<double, kMaxDegree + 1> xp{}, yp{};
  xp[0] = yp[0] = 1.0;
  for (int i = 1; i <= degree; ++i) {
    xp[static_cast<std::size_t>(i)] = xp[static_cast<std::size_t>(i - 1)] * x;
    yp[static_cast<std::size_t>(i)] = yp[static_cast<std::size_t>(i - 1)] * y;
  }
  int k = 0;
  for (int d = 0; d <= degree; ++d)
    for (int j = 0; j <= d; ++j) out[k++] = xp[static_cast<std::size_t>(d - j)] * yp[static_cast<std::size_t>(j)];
}

constexpr int kMaxMonomials = (kMaxDegree + 1) * (kMaxDegree + 2) / 2;
using Coefficients = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxMonomials, 1>;

// Per-thread buffers of the fits, reused from vertex to vertex.
struct JetScratch {
  Eigen::MatrixXd A;  // weighted monomials, one row per neighbour kept
  Eigen::VectorXd b;  // weighted heights
  std::vector<double> row;
};

struct JetFit {
  bool ok = false;
  Coefficients c;  // coefficients in the scaled coordinates (x / r, y / r), z in mm
  double r = 0.0;  // the neighbourhood's reach, mm: the scale of x and y
};

// The jet at the vertex at p with normal n over its neighbours nb (squared
// distances d2). Local frame: z = normal, x/y any orthonormal pair, scaled
// by the neighbourhood's reach r so that the monomials are O(1) and the
// normal equations stay well conditioned. Gaussian weights over the
// neighbourhood reduce the bias of distant points; points on a facing sheet
// (normal opposed) are dropped. Weighted least squares by the normal
// equations (15 x 15 at degree 4: a fifth of the Householder QR's time over
// 300 neighbours, fixed-size storage: no allocation per vertex); a nearly
// singular system (points on a line, too few distinct ones) is solved by
// the column-pivoting QR instead.
JetFit fit_jet(const Mesh& m, const MatrixX3d& normals, const std::vector<unsigned>& nb, const std::vector<double>& d2,
               const Eigen::Vector3d& p, const Eigen::Vector3d& n, const FeatureOptions& o, JetScratch& s) {
  const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
  const double reach2 = *std::max_element(d2.begin(), d2.end());
  const double h2 = reach2 / 4.0 + 1e-300;
  JetFit fit;
  fit.r = std::sqrt(reach2) + 1e-300;
  const int nc = static_cast<int>(s.row.size());
  s.A.resize(static_cast<Eigen::Index>(nb.size()), nc);
  s.b.resize(static_cast<Eigen::Index>(nb.size()));
  Eigen::Index rows = 0;
  for (std::size_t j = 0; j < nb.size(); ++j) {
    if (normals.row(nb[j]).dot(n) < o.jet_normal_cos) continue;
    const Eigen::Vector3d q = Eigen::Vector3d(m.V.row(nb[j])) - p;
    const double w = std::exp(-d2[j] / (4.0 * h2));  // sqrt of the Gaussian weight
    monomials(q.dot(t1) / fit.r, q.dot(t2) / fit.r, o.jet_degree, s.row.data());
    for (int i = 0; i < nc; ++i) s.A(rows, i) = w * s.row[static_cast<std::size_t>(i)];
    s.b(rows) = w * q.dot(n);
    ++rows;
  }
  if (rows < nc + 2) return fit;
  // A^T A and A^T b by Eigen's blocked, vectorised products.
  using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMonomials, kMaxMonomials>;
  const auto Ar = s.A.topRows(rows);
  Normal N = Normal::Zero(nc, nc);
  N.selfadjointView<Eigen::Lower>().rankUpdate(Ar.transpose());
  const Coefficients y = Ar.transpose() * s.b.head(rows);
  const Eigen::LDLT<Normal> ldlt(N.selfadjointView<Eigen::Lower>());
  constexpr double kMinReciprocalCondition = 1e-12;
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > kMinReciprocalCondition)
    fit.c = ldlt.solve(y);
  else
    fit.c = Ar.colPivHouseholderQr().solve(s.b.head(rows));
  fit.ok = fit.c.allFinite();
  return fit;
}

}  // namespace

void jet_curvature(const Mesh& m, const FeatureOptions& o, MeshFeatures& out) {
  const Eigen::Index nv = m.V.rows();
  if (o.jet_degree < 2 || o.jet_degree > kMaxDegree)
    throw InputError("jet degree must be 2, 3 or 4", {{}, {}, "[features] jet_degree"});
  const int nc = monomial_count(o.jet_degree);
  const auto k = static_cast<std::size_t>(std::max(o.jet_neighbours, nc + 4));
  if (o.jet_radius_mm <= 0 && static_cast<Eigen::Index>(k) > nv)
    throw InputError("mesh has " + std::to_string(nv) + " vertices, fewer than the " + std::to_string(k) +
                         " neighbours a jet fit needs",
                     {{}, {}, "[features] jet_neighbours"}, "use a denser mesh or fewer neighbours");
  const KdTree tree(m.V);
  out.k1.setZero(nv);
  out.k2.setZero(nv);
  out.H.setZero(nv);
  out.K.setZero(nv);
#pragma omp parallel
  {
    std::vector<std::pair<unsigned, double>> ball;
    double hint2 = 0.0;  // squared search radius for the next query (0: not yet known)
    std::vector<unsigned> nb;
    std::vector<double> nb_d2;
    JetScratch scratch;
    scratch.row.resize(static_cast<std::size_t>(nc));
#pragma omp for schedule(dynamic, 256)
    for (Eigen::Index v = 0; v < nv; ++v) {
      const Eigen::Vector3d p = m.V.row(v), n = out.vertex_normals.row(v);
      if (n.squaredNorm() == 0) continue;  // isolated vertex
      nb.clear();
      nb_d2.clear();
      if (o.jet_radius_mm > 0)
        tree.radius(p.data(), o.jet_radius_mm * o.jet_radius_mm, ball);
      else  // from the last vertex's reach, a little wider: neighbouring vertices mostly follow each other
        hint2 = 1.2 * tree.knn_by_radius(p.data(), k, hint2, ball);
      for (const auto& [i, dd] : ball) {
        nb.push_back(i);
        nb_d2.push_back(dd);
      }
      const JetFit fit = fit_jet(m, out.vertex_normals, nb, nb_d2, p, n, o, scratch);
      if (!fit.ok) continue;
      const Coefficients& c = fit.c;
      const double r = fit.r;
      // Graph z = h(x, y) at the origin, back from the scaled coordinates:
      // h_x = c1 / r, h_y = c2 / r, h_xx = 2 c3 / r^2, h_xy = c4 / r^2,
      // h_yy = 2 c5 / r^2.
      const double hx = c(1) / r, hy = c(2) / r, hxx = 2 * c(3) / (r * r), hxy = c(4) / (r * r),
                   hyy = 2 * c(5) / (r * r);
      const double g = 1.0 + hx * hx + hy * hy, sq = std::sqrt(g);
      Eigen::Matrix2d I, II;
      I << 1 + hx * hx, hx * hy, hx * hy, 1 + hy * hy;
      II << hxx / sq, hxy / sq, hxy / sq, hyy / sq;
      // Shape operator I^-1 II; with z along the outward normal a convex
      // surface curves towards -z, so the convention flips the sign.
      const Eigen::Matrix2d S = -(I.inverse() * II);
      const double H = 0.5 * S.trace(), K = S.determinant();
      set_curvature(out, v, H, K);
    }
  }
}

}  // namespace cranio::surface_detail
