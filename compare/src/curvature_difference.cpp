// Formulas 3.12 (curvature difference), 3.15 and 3.16 (changed area).
#include <cranio/compare.h>
#include <cranio/core/error.h>

#include <cmath>
#include <string>

namespace cranio {

double curvature_difference(double kx, double ky, double beta, DifferenceDenominator mode, double floor) {
  const double num = std::abs(kx - ky);
  if (num == 0.0) return 0.0;
  // Both denominators are floored: on flat regions (a cut base, a cheek)
  // both curvatures are ~0 and their ratio would be pure rounding noise.
  const double den =
      std::max(mode == DifferenceDenominator::AbsSum ? std::abs(kx) + std::abs(ky) : std::abs(kx + ky), floor);
  if (!(den > 0.0)) return 1.0 - std::exp(-beta);  // only reachable with floor 0: treat as ratio 1
  return 1.0 - std::exp(-beta * num / den);
}

namespace {
// Throws InputError naming the [compare.curvature] key that cannot work.
void check_curvature_options(const CurvatureOptions& o) {
  const auto bad = [](const std::string& key, const std::string& problem) {
    throw InputError(key + " " + problem, {{}, {}, "[compare.curvature] " + key});
  };
  if (!(o.alpha_principal > 0.0)) bad("alpha_principal", "must be positive (mm)");
  if (!(o.alpha_gaussian > 0.0)) bad("alpha_gaussian", "must be positive (mm^2)");
  if (!(o.beta > 0.0 && std::isfinite(o.beta))) bad("beta", "must be positive");
  if (!(o.dc_epsilon >= 0.0 && std::isfinite(o.dc_epsilon))) bad("dc_epsilon", "must be 0 or more");
  if (o.thresholds.empty()) bad("thresholds", "must list at least one threshold");
  for (double t : o.thresholds)
    if (!(t > 0.0 && t < 1.0)) bad("thresholds", "must each lie in (0, 1): DC is in [0, 1)");
}

Eigen::VectorXd differences(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXi& partner,
                            const CurvatureOptions& o) {
  Eigen::VectorXd out(a.size());
  double mean_abs = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) mean_abs += std::abs(a(i)) + std::abs(b(partner(i)));
  mean_abs /= static_cast<double>(std::max<Eigen::Index>(1, a.size()));
  const double floor = o.dc_epsilon * mean_abs;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    out(i) = curvature_difference(a(i), b(partner(i)), o.beta, o.dc_denominator, floor);
  return out;
}
}  // namespace

CurvatureDifferences curvature_differences(const MeshFeatures& a, const MeshFeatures& b, const Eigen::VectorXi& partner,
                                           const CurvatureOptions& o) {
  check_curvature_options(o);
  if (partner.size() != a.H.size())
    throw InputError("correspondence has " + std::to_string(partner.size()) + " entries for " +
                     std::to_string(a.H.size()) + " vertices");
  for (Eigen::Index i = 0; i < partner.size(); ++i)
    if (partner(i) < 0 || partner(i) >= b.H.size())
      throw InputError("correspondence entry " + std::to_string(i) + " points outside the other mesh");
  return {differences(a.k1, b.k1, partner, o), differences(a.k2, b.k2, partner, o), differences(a.H, b.H, partner, o),
          differences(a.K, b.K, partner, o)};
}

ChangedArea changed_area(const CurvatureDifferences& dc, const MeshFeatures& a, const CurvatureOptions& o) {
  check_curvature_options(o);
  ChangedArea out;
  out.thresholds = o.thresholds;
  const Eigen::VectorXd* maps[4] = {&dc.k1, &dc.k2, &dc.H, &dc.K};
  for (double t : o.thresholds) {
    std::array<double, 4> row{};
    for (int c = 0; c < 4; ++c) {
      double changed = 0.0;  // sum of D*(x_i) S_around(x_i), D* = [DC >= t]
      for (Eigen::Index i = 0; i < maps[c]->size(); ++i)
        if ((*maps[c])(i) >= t) changed += a.vertex_area(i);
      row[static_cast<std::size_t>(c)] = a.total_area_mm2 > 0 ? changed / a.total_area_mm2 : 0.0;
    }
    out.ds.push_back(row);
  }
  return out;
}

}  // namespace cranio
