// Whether a frame agrees with the head's anatomy: its x axis with the
// symmetry plane's normal, anterior with the nose tip's outward normal,
// superior with the side of the nasal dorsum. Only decisive cues count.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "anatomical_cues.h"

namespace cranio::compare_detail {
namespace {

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

}  // namespace

Anatomy read_anatomy(const Mesh& scan, const ClosestPoint& closest, const AnatomyOptions& o) {
  Anatomy a;
  if (!o.enabled) return a;
  a.checked = true;
  a.plane = find_symmetry_plane(scan, closest, o);
  a.nose = find_nose_tip(scan, a.plane, o);
  return a;
}

AnatomyEvidence anatomy_agreement(const Anatomy& a, const Eigen::Matrix3d& R, const AnatomyOptions& o) {
  AnatomyEvidence e;
  if (!a.checked) return e;
  e.checked = true;
  e.symmetry_rms_mm = a.plane.rms_mm;
  e.symmetry_contrast = a.plane.runner_up_ratio;
  e.plane_decisive = a.plane.runner_up_ratio >= o.min_symmetry_contrast;
  const Eigen::Vector3d lateral = R.transpose() * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d anterior = R.transpose() * -Eigen::Vector3d::UnitY();
  const Eigen::Vector3d superior = R.transpose() * Eigen::Vector3d::UnitZ();
  e.lateral_deg = std::min(angle_deg(lateral, a.plane.normal), angle_deg(lateral, -a.plane.normal));
  e.nose_found = a.nose.found;
  e.nose_prominence = a.nose.prominence;
  e.nose_isolation = a.nose.isolation;
  e.dorsum_contrast = a.nose.dorsum_contrast;
  e.dorsum_decisive = a.nose.found && a.nose.dorsum_contrast >= o.min_dorsum_contrast;
  e.nose_tip = a.nose.point;
  e.nose_anterior_deg = a.nose.found ? angle_deg(a.nose.outward, anterior) : 0.0;
  const bool lateral_ok = !e.plane_decisive || e.lateral_deg <= o.agree_lateral_deg;
  const bool anterior_ok = !a.nose.found || e.nose_anterior_deg <= o.max_nose_anterior_deg;
  const bool superior_ok = !e.dorsum_decisive || a.nose.superior.dot(superior) > 0.0;
  e.agrees = lateral_ok && anterior_ok && superior_ok;
  return e;
}

}  // namespace cranio::compare_detail
