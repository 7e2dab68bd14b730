// Formula 3.13 (azimuth/elevation histogram weighted by c(H)) and 3.14
// (asymmetry), with the posterior counterparts.
#include <cranio/compare.h>
#include <cranio/core/error.h>

#include <cmath>
#include <numbers>

namespace cranio {

Eigen::Vector3d head_to_thesis_frame(const Eigen::Vector3d& v) {
  return {-v.x(), -v.y(), v.z()};
}

std::pair<double, double> azimuth_elevation(const Eigen::Vector3d& n) {
  const double r = std::hypot(n.x(), n.z());
  if (r == 0.0) return {0.0, n.y() >= 0 ? std::numbers::pi / 2 : -std::numbers::pi / 2};
  const double theta = std::acos(std::clamp(n.x() / r, -1.0, 1.0));
  return {n.z() >= 0 ? theta : -theta, std::atan(n.y() / r)};
}

double NormalHistogram::sum(double az_min, double az_max, double el_min, double el_max) const {
  if (az_min > az_max) std::swap(az_min, az_max);
  if (el_min > el_max) std::swap(el_min, el_max);
  double s = 0.0;
  for (int e = 0; e < elevation_bins; ++e) {
    const double el = -90.0 + (e + 0.5) * 180.0 / elevation_bins;
    if (el < el_min || el > el_max) continue;
    for (int a = 0; a < azimuth_bins; ++a) {
      const double az = -180.0 + (a + 0.5) * 360.0 / azimuth_bins;
      if (az >= az_min && az <= az_max) s += weight(e, a);
    }
  }
  return s;
}

FlatnessScores flatness_scores(const MatrixX3d& normals, const Eigen::VectorXd& H, const Eigen::VectorXd& area,
                               const CompareOptions& o) {
  if (o.azimuth_bins < 1 || o.elevation_bins < 1) throw InputError("histogram bins must be positive");
  if (H.size() != normals.rows() || area.size() != normals.rows())
    throw InputError("normals, curvature and areas disagree in length");
  FlatnessScores s;
  NormalHistogram& h = s.histogram;
  h.azimuth_bins = o.azimuth_bins;
  h.elevation_bins = o.elevation_bins;
  h.weight.setZero(o.elevation_bins, o.azimuth_bins);
  const double mean_area = area.size() ? area.mean() : 1.0;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (Eigen::Index i = 0; i < normals.rows(); ++i) {
    const Eigen::Vector3d n = head_to_thesis_frame(normals.row(i).transpose());
    if (n.squaredNorm() == 0) continue;
    const auto [az, el] = azimuth_elevation(n);
    const int a = std::clamp(static_cast<int>((az * kDeg + 180.0) / 360.0 * o.azimuth_bins), 0, o.azimuth_bins - 1);
    const int e = std::clamp(static_cast<int>((el * kDeg + 90.0) / 180.0 * o.elevation_bins), 0, o.elevation_bins - 1);
    // The weight is c(H) (3.11) clamped at 0: weights must not be negative.
    double w = normalised_curvature(H(i), o.alpha_principal, NegativeCurvature::Clamp);
    if (o.area_weighted_histogram) w *= area(i) / mean_area;
    h.weight(e, a) += w;
  }
  const double ae0 = o.anterior_elevation_min_deg, ae1 = o.anterior_elevation_max_deg;
  const double pe0 = o.posterior_elevation_min_deg, pe1 = o.posterior_elevation_max_deg;
  s.LAFS = h.sum(30, 90, ae0, ae1);
  s.RAFS = h.sum(90, 150, ae0, ae1);
  s.AS = s.LAFS + s.RAFS > 0 ? (s.LAFS - s.RAFS) / (s.LAFS + s.RAFS) : 0.0;
  s.LPFS = h.sum(-90, -30, pe0, pe1);
  s.RPFS = h.sum(-150, -90, pe0, pe1);
  s.PAS = s.LPFS + s.RPFS > 0 ? (s.LPFS - s.RPFS) / (s.LPFS + s.RPFS) : 0.0;
  return s;
}

}  // namespace cranio
