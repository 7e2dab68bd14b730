// Formulas 3.10 (false colour) and 3.11 (curvature normalisation).
#include <cranio/compare.h>

#include <algorithm>
#include <cmath>

namespace cranio {

Eigen::Vector3d false_color(double c) {
  c = std::clamp(c, 0.0, 1.0);
  if (c < 0.5) return {0.0, 2.0 * c, 1.0 - 2.0 * c};
  return {2.0 * c - 1.0, 2.0 - 2.0 * c, 0.0};  // c = 0.5 is green from either branch
}

double normalised_curvature(double k, double alpha, NegativeCurvature mode) {
  if (mode == NegativeCurvature::Clamp) return std::max(0.0, 1.0 - std::exp(-alpha * k));
  const double m = 1.0 - std::exp(-alpha * std::abs(k));
  return 0.5 + 0.5 * (k < 0 ? -m : m);
}

}  // namespace cranio
