// The atlas's quality gate (docs/atlas.md, "Quality gate"): whether a
// registered member landed on the mean, by limits relative to the bin's
// earlier members.
#include <cranio/core/closest_point.h>
#include <cranio/core/share_on_surface.h>
#include <cranio/core/text_format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "member.h"

namespace cranio::atlas_detail {
namespace {

std::string num(double x, int digits) {
  return fixed_number(x, digits, "nan");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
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
  m.overlap = share_on_surface(ClosestPoint(atlas.mesh, 6), moved, m.overlap_distance_mm).share;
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
