// Formula 3.13 (azimuth/elevation histogram weighted by c(H)) and 3.14
// (asymmetry), with the posterior counterparts.
#include <cranio/compare.h>
#include <cranio/core/error.h>

#include "histogram_bins.h"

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

namespace {

// Azimuth bins of a normal (thesis frame) with their shares of its weight.
// The left-right mirror (x -> -x) maps azimuth theta to 180 - theta (or
// -180 - theta): the bin is found from phi = acos(|x| / r), which a normal
// and its mirror image share bit for bit, so mirrored normals land in
// mirrored bins exactly; a normal on a bin edge (the midline, the band
// limits) gives half its weight to each side, so neither side is favoured.
struct AzimuthBins {
  int first = 0, second = 0;
  double first_share = 1.0;
};

// Normals this close to an edge (in bins) count as on it: a normal and its
// mirror image computed by other floating-point paths agree to far less.
constexpr double kEdgeTolerance = 1e-9;

AzimuthBins azimuth_bins(const Eigen::Vector3d& n, int bins) {
  const double r = std::hypot(n.x(), n.z());
  const double phi = r > 0.0 ? std::acos(std::clamp(std::abs(n.x()) / r, 0.0, 1.0)) : 0.5 * std::numbers::pi;
  const double q = phi / (2.0 * std::numbers::pi) * bins;  // bins from the +x or -x axis, <= bins/4
  double whole = std::floor(q);
  double frac = q - whole;
  if (frac > 1.0 - kEdgeTolerance) {
    whole += 1.0;
    frac = 0.0;
  }
  const bool on_edge = frac < kEdgeTolerance;
  const int k = static_cast<int>(whole);
  // Bin coordinate u = (theta + 180) / 360 * bins, theta = +-phi (x >= 0)
  // or +-(180 - phi) (x < 0), signed by z: u = half +- (edge +- frac) with
  // `edge` the whole bins between theta = 0 and the normal's edge.
  const int half = bins / 2;
  const bool plus_x = n.x() >= 0.0;  // -0.0 too: the midline is one case
  const bool upper = n.z() >= 0.0;
  const int edge = plus_x ? k : half - k;
  auto wrap = [bins](int b) { return ((b % bins) + bins) % bins; };
  AzimuthBins out;
  if (on_edge) {
    const int e = upper ? half + edge : half - edge;  // the edge at u = e
    out.first = wrap(e - 1);
    out.second = wrap(e);
    out.first_share = 0.5;
    return out;
  }
  // Off an edge: u = half + s (edge + frac) with s = +1 (x >= 0) or, for
  // x < 0, u = half + s (edge - frac); the bin is floor(u).
  int b = 0;
  if (plus_x)
    b = upper ? half + edge : half - edge - 1;
  else
    b = upper ? half + edge - 1 : half - edge;
  out.first = out.second = wrap(b);
  return out;
}

// Elevation bins of a normal with their shares. A normal on an edge between
// two elevation bins (within kEdgeTolerance, as for azimuth) gives half to
// each: a normal whose elevation is 0 to rounding (a head's equator), computed
// for a surface and for its mirror image, then lands alike on both, whatever
// the sign of the rounding error.
struct ElevationBins {
  int first = 0, second = 0;
  double first_share = 1.0;
};

ElevationBins elevation_bins(const Eigen::Vector3d& n, int bins) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const double q = (azimuth_elevation(n).second * kDeg + 90.0) / 180.0 * bins;
  const double edge = std::round(q);
  ElevationBins out;
  if (std::abs(q - edge) < kEdgeTolerance && edge > 0.0 && edge < bins) {
    out.first = static_cast<int>(edge) - 1;
    out.second = static_cast<int>(edge);
    out.first_share = 0.5;
    return out;
  }
  out.first = out.second = std::clamp(static_cast<int>(std::floor(q)), 0, bins - 1);
  return out;
}

}  // namespace

void add_to_histogram(NormalHistogram& h, const Eigen::Vector3d& dir_thesis, double w) {
  const ElevationBins e = elevation_bins(dir_thesis, h.elevation_bins);
  const AzimuthBins a = azimuth_bins(dir_thesis, h.azimuth_bins);
  for (const auto& [row, row_share] : {std::pair{e.first, e.first_share}, std::pair{e.second, 1.0 - e.first_share}}) {
    if (row_share <= 0.0) continue;
    h.weight(row, a.first) += row_share * a.first_share * w;
    if (a.first_share < 1.0) h.weight(row, a.second) += row_share * (1.0 - a.first_share) * w;
  }
}

void check_bins(const NormalHistogramOptions& o) {
  if (o.azimuth_bins < 2 || o.azimuth_bins % 2 != 0 || o.elevation_bins < 1)
    throw InputError("azimuth_bins must be even (left and right mirror each other) and elevation_bins positive",
                     {{}, {}, "[compare.histogram] azimuth_bins"});
}

FlatnessScores flatness_scores(const MatrixX3d& normals, const Eigen::VectorXd& H, const Eigen::VectorXd& area,
                               const NormalHistogramOptions& o, const CurvatureOptions& curvature) {
  check_bins(o);
  if (H.size() != normals.rows() || area.size() != normals.rows())
    throw InputError("normals, curvature and areas disagree in length");
  FlatnessScores s;
  NormalHistogram& h = s.histogram;
  h.azimuth_bins = o.azimuth_bins;
  h.elevation_bins = o.elevation_bins;
  h.weight.setZero(o.elevation_bins, o.azimuth_bins);
  const double mean_area = area.size() ? area.mean() : 1.0;
  for (Eigen::Index i = 0; i < normals.rows(); ++i) {
    const Eigen::Vector3d n = head_to_thesis_frame(normals.row(i).transpose());
    if (n.squaredNorm() == 0) continue;
    // The weight is c(H) (3.11) clamped at 0: weights must not be negative.
    double w = normalised_curvature(H(i), curvature.alpha_principal, NegativeCurvature::Clamp);
    if (o.area_weighted) w *= area(i) / mean_area;
    add_to_histogram(h, n, w);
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
