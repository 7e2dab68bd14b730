// The atlas's quality gate (docs/atlas.md, "Quality gate"): whether a
// registered member landed on the mean, by limits relative to the bin's
// earlier members.
#include <cranio/core/closest_point.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "member.h"

namespace cranio::atlas_detail {
namespace {

std::string num(double x, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Share of the points within `limit` of the mesh's surface, among those the
// mesh covers: a point whose closest point lies on an open rim of the mean
// is beyond it (open vaults differ in how far down they reach) and counts
// neither way.
double share_on_surface(const Mesh& mesh, const MatrixX3d& points, double limit) {
  const ClosestPoint closest(mesh, 6);
  Eigen::Index covered = 0, near = 0;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Eigen::Vector3d p = points.row(i).transpose();
    const ClosestPoint::Hit h = closest.nearest(p);
    if (h.on_boundary) continue;
    ++covered;
    if ((h.point - p).norm() <= limit) ++near;
  }
  return covered == 0 ? 0.0 : static_cast<double>(near) / static_cast<double>(covered);
}

}  // namespace

MemberQuality member_quality(const Atlas& atlas, const MatrixX3d& moved, double rms_mm, double rotation_deg,
                             const AtlasOptions& o) {
  const AtlasQualityOptions& q = o.quality;
  MemberQuality m;
  m.rms_mm = rms_mm;
  m.rotation_deg = rotation_deg;
  m.rms_limit_mm = q.max_rms_mm;
  std::vector<double> history;
  std::copy_if(atlas.member_rms.begin(), atlas.member_rms.end(), std::back_inserter(history),
               [](double r) { return std::isfinite(r) && r > 0.0; });
  if (static_cast<int>(history.size()) >= std::max(q.min_history, 1)) {
    m.bin_median_rms_mm = median(history);
    m.rms_limit_mm = std::min(q.max_rms_mm, q.max_rms_ratio * m.bin_median_rms_mm);
  }
  // The reach grows with the RMS limit: members of a varied bin lie further
  // from the mean everywhere, not only where they are misregistered.
  m.overlap_distance_mm = std::max(q.overlap_distance_mm, m.rms_limit_mm);
  m.overlap = share_on_surface(atlas.mesh, moved, m.overlap_distance_mm);
  std::vector<std::string> failed;
  if (!(rms_mm <= m.rms_limit_mm)) {
    std::string why = "registration rms " + num(rms_mm, 2) + " mm over the limit " + num(m.rms_limit_mm, 2) + " mm";
    if (std::isfinite(m.bin_median_rms_mm))
      why += " (the lesser of " + num(q.max_rms_mm, 2) + " mm and " + num(q.max_rms_ratio, 1) + " x the bin's median " +
             num(m.bin_median_rms_mm, 2) + " mm)";
    failed.push_back(why);
  }
  if (m.overlap < q.min_overlap)
    failed.push_back("only " + num(100.0 * m.overlap, 1) + " % of it within " + num(m.overlap_distance_mm, 1) +
                     " mm of the mean (at least " + num(100.0 * q.min_overlap, 0) + " %)");
  if (rotation_deg > q.max_pose_deg)
    failed.push_back("turned by " + num(rotation_deg, 1) + " degrees onto the mean, more than its frame allows (" +
                     num(q.max_pose_deg, 0) + ")");
  m.passed = failed.empty();
  for (std::size_t i = 0; i < failed.size(); ++i) m.failures += (i ? "; " : "") + failed[i];
  return m;
}

}  // namespace cranio::atlas_detail
