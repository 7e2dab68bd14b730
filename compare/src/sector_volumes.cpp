// Flatness and asymmetry by sector volumes (the default preset's measure;
// docs/comparison.md): how much of the head's volume lies in each of the
// four flatness sectors, seen from the head's centre. Any flattening, a
// planar cut or a gentle indentation, moves the surface inwards and so
// takes volume out of its sector; the sign cannot flip with the profile.
#include <cranio/compare.h>
#include <cranio/core/error.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <tuple>

#include "histogram_bins.h"
#include "sphere_fit.h"

namespace cranio {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

// Membership of u (degrees) in [lo, hi] with linear ramps `ramp` wide
// centred on both limits: continuous, so that no face jumps between
// sectors when the surface moves a little.
double soft_box(double u, double lo, double hi, double ramp) {
  return std::clamp((u - lo) / ramp + 0.5, 0.0, 1.0) * std::clamp((hi - u) / ramp + 0.5, 0.0, 1.0);
}

// Shares of a direction (thesis frame) in the four sectors: LA, RA, LP, RP.
// theta is the angle from the anterior midline (z > 0) round to the
// posterior one, 0..180 degrees, from |x| so that mirror images get exactly
// mirrored shares; signed towards the patient's right (thesis +x). The
// anterior sectors reach reach_deg from the anterior midline, the
// posterior ones as far from the posterior midline, each in its elevation
// band (degrees up; the thesis frame's y points down). Both ramps run on
// across the coronal plane (theta = 90), so a face crossing it hands its
// volume from one band to the other continuously: a hard switch at z = 0,
// where the bands differ, made AS jump by 1e-4 as the centre moved with a
// flattening.
std::array<double, 4> sector_shares(const Eigen::Vector3d& d, const SectorOptions& o,
                                    const NormalHistogramOptions& bins) {
  const double r = std::hypot(d.x(), d.z());
  if (r == 0.0) return {0, 0, 0, 0};
  const double theta = std::atan2(std::abs(d.x()), d.z()) * kDeg;
  const double front = std::copysign(theta, d.x()), back = std::copysign(180.0 - theta, d.x());
  const double up = std::atan(-d.y() / r) * kDeg;
  const double ramp_az = 360.0 / bins.azimuth_bins, ramp_el = 180.0 / bins.elevation_bins;
  const double reach = o.reach_deg;
  const double anterior = soft_box(up, o.anterior_min_deg, o.anterior_max_deg, ramp_el);
  const double posterior = soft_box(up, o.posterior_min_deg, o.posterior_max_deg, ramp_el);
  return {soft_box(-front, 0.0, reach, ramp_az) * anterior, soft_box(front, 0.0, reach, ramp_az) * anterior,
          soft_box(-back, 0.0, reach, ramp_az) * posterior, soft_box(back, 0.0, reach, ramp_az) * posterior};
}

}  // namespace

FlatnessScores sector_scores(const Mesh& head, const SectorOptions& o, const NormalHistogramOptions& bins) {
  check_bins(bins);
  if (!(o.reach_deg > 0.0 && o.reach_deg <= 90.0))
    throw InputError("reach_deg must be in (0, 90]", {{}, {}, "[compare.sectors] reach_deg"});
  for (const auto& [lo, hi, key] : {std::tuple{o.anterior_min_deg, o.anterior_max_deg, "anterior"},
                                    std::tuple{o.posterior_min_deg, o.posterior_max_deg, "posterior"}})
    if (!(lo >= -90.0 && lo < hi && hi <= 90.0))
      throw InputError(std::string(key) + "_min_deg must be below " + key + "_max_deg, both in [-90, 90]",
                       {{}, {}, std::string("[compare.sectors] ") + key + "_min_deg"});
  if (head.F.rows() == 0) throw InputError("the surface has no faces", {{}, {}, "flatness sectors"});
  // The centre of the fitted sphere: the same point for any sampling of the
  // surface, and where the head's centre is even on an open scan.
  const std::optional<compare_detail::Sphere> sphere = compare_detail::fit_sphere(head);
  if (!sphere)
    throw InputError("the surface is too flat or too small to find the head's centre", {{}, {}, "flatness sectors"},
                     "give the whole head surface, not a patch of it");
  const Eigen::Vector3d centre = sphere->centre;
  // Each face's cone from the centre (signed tetrahedron volume, mm^3),
  // shared among the sectors by the direction of the face's centroid; the
  // histogram keeps the volume per direction bin for display.
  FlatnessScores s;
  NormalHistogram& h = s.histogram;
  h.azimuth_bins = bins.azimuth_bins;
  h.elevation_bins = bins.elevation_bins;
  h.weight.setZero(bins.elevation_bins, bins.azimuth_bins);
  double total = 0.0;
  std::array<double, 4> sector{0, 0, 0, 0};
  for (Eigen::Index f = 0; f < head.F.rows(); ++f) {
    const Eigen::Vector3d a = head.V.row(head.F(f, 0)).transpose() - centre;
    const Eigen::Vector3d b = head.V.row(head.F(f, 1)).transpose() - centre;
    const Eigen::Vector3d c = head.V.row(head.F(f, 2)).transpose() - centre;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Eigen::Vector3d g = head_to_thesis_frame((a + b + c) / 3.0);
    total += v;
    if (g.squaredNorm() == 0.0) continue;
    add_to_histogram(h, g, v);
    const std::array<double, 4> share = sector_shares(g, o, bins);
    for (int k = 0; k < 4; ++k) sector[static_cast<std::size_t>(k)] += share[static_cast<std::size_t>(k)] * v;
  }
  if (!(total > 0.0))
    throw InputError("the surface encloses no volume around its centre", {{}, {}, "flatness sectors"},
                     "orient the faces outward (cranio mesh info reports inconsistent edges)");
  s.LAFS = sector[0] / total;
  s.RAFS = sector[1] / total;
  s.LPFS = sector[2] / total;
  s.RPFS = sector[3] / total;
  s.AS = s.LAFS + s.RAFS > 0 ? (s.LAFS - s.RAFS) / (s.LAFS + s.RAFS) : 0.0;
  s.PAS = s.LPFS + s.RPFS > 0 ? (s.LPFS - s.RPFS) / (s.LPFS + s.RPFS) : 0.0;
  return s;
}

}  // namespace cranio
