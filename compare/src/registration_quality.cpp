// Whether b's registration landed it on a (compare.h, [compare.quality];
// docs/comparison.md, "Registration quality").
#include <cranio/compare.h>
#include <cranio/core/closest_point.h>
#include <cranio/core/share_on_surface.h>
#include <cranio/core/text_format.h>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace cranio {
namespace {

std::string num(double x, int digits) {
  return fixed_number(x, digits, "nan");
}

}  // namespace

RegistrationQuality registration_quality(const Mesh& a, const RegistrationResult& r, const CompareQualityOptions& o) {
  RegistrationQuality q;
  q.rms_mm = r.rms;
  // The linear part's nearest rotation and its mean scale (rigid: R and s).
  const Eigen::Matrix3d L = r.transform.topLeftCorner<3, 3>();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(L, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) R = svd.matrixU() * Eigen::Vector3d(1, 1, -1).asDiagonal() * svd.matrixV().transpose();
  q.rotation_deg = std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  q.scale = std::cbrt(std::abs(L.determinant()));
  const SurfaceShare share = share_on_surface(ClosestPoint(a, 6), r.moved, o.overlap_distance_mm);
  q.overlap = share.share;
  q.median_mm = share.median_mm;
  q.covered = share.covered;
  std::vector<std::string> failed;
  if (q.overlap < o.min_overlap)
    failed.push_back("only " + num(100.0 * q.overlap, 1) + " % of b within " + num(o.overlap_distance_mm, 1) +
                     " mm of a (at least " + num(100.0 * o.min_overlap, 0) + " %)");
  if (!(q.median_mm <= o.max_median_mm))
    failed.push_back("b lies " + num(q.median_mm, 2) + " mm from a at the median (at most " + num(o.max_median_mm, 1) +
                     " mm)");
  if (q.rotation_deg > o.max_rotation_deg)
    failed.push_back("b was turned by " + num(q.rotation_deg, 1) + " degrees onto a (at most " +
                     num(o.max_rotation_deg, 0) + ": the surfaces are in different frames)");
  q.passed = failed.empty();
  for (std::size_t i = 0; i < failed.size(); ++i) q.failures += (i ? "; " : "") + failed[i];
  return q;
}

}  // namespace cranio
