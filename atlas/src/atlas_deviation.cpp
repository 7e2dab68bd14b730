// A surface against an atlas: signed distances along the atlas mean's
// normals and z-scores (docs/atlas.md, "Per-vertex statistics").
#include <cranio/atlas.h>
#include <cranio/core/closest_point.h>

#include <cmath>
#include <limits>

#include "deviation.h"
#include "member.h"

namespace cranio {

namespace atlas_detail {

AtlasDeviation deviation_at(const Atlas& atlas, const MatrixX3d& V, const MatrixX3d& normals,
                            const ClosestPoint& closest, const AtlasOptions& o) {
  const Eigen::VectorXd sd = atlas.std_mm();
  // A new subject differs from a mean of n members by the spread and by the
  // mean's own error, sigma / sqrt(n); and s itself is estimated from n
  // members. So d / (s sqrt(1 + 1/n)) is Student-t with n - 1 degrees of
  // freedom, which the prediction z maps onto the normal scale (Wallace
  // 1959: z = sqrt(nu ln(1 + t^2 / nu)) (8 nu + 1) / (8 nu + 3)), so that
  // |z| > 2 means what it means for a normal variable. With the second pass
  // n is the count of members that cover the vertex.
  const bool per_vertex = atlas.statistic == AtlasSpread::SecondPass && atlas.spread_count.size() == sd.size();
  auto members_at = [&](Eigen::Index j) {
    return per_vertex ? atlas.spread_count(j) : static_cast<double>(atlas.members);
  };
  auto z_of = [&](double distance, Eigen::Index j) {
    const double n = members_at(j);
    if (!o.predictive_z || n < 2.0) return distance / std::max(sd(j), o.std_floor_mm);
    const double t = distance / std::max(sd(j) * std::sqrt(1.0 + 1.0 / n), o.std_floor_mm);
    const double nu = n - 1.0;
    return std::copysign(std::sqrt(nu * std::log1p(t * t / nu)) * (8.0 * nu + 1.0) / (8.0 * nu + 3.0), t);
  };
  AtlasDeviation d;
  const Eigen::Index nv = V.rows();
  d.signed_distance_mm.resize(nv);
  d.z.resize(nv);
  const double nan = std::numeric_limits<double>::quiet_NaN();
#pragma omp parallel for schedule(static)
  for (Eigen::Index j = 0; j < nv; ++j) {
    const Eigen::Vector3d R = V.row(j).transpose();
    const ClosestPoint::Hit hit = closest.nearest(R);
    if (hit.on_boundary) {
      d.signed_distance_mm(j) = d.z(j) = nan;
      continue;
    }
    const Eigen::Vector3d delta = hit.point - R;
    const double s = delta.norm() * (delta.dot(normals.row(j).transpose()) < 0 ? -1.0 : 1.0);
    d.signed_distance_mm(j) = s;
    d.z(j) = z_of(s, j);
  }
  d.uncovered = d.signed_distance_mm.array().isNaN().count();
  return d;
}

}  // namespace atlas_detail

AtlasDeviation atlas_deviation(const Atlas& atlas, const Mesh& surface, const AtlasOptions& o) {
  const MeshFeatures f = compute_features(atlas.mesh, o.features);
  const ClosestPoint closest(surface, static_cast<std::size_t>(o.closest_point_candidates));
  return atlas_detail::deviation_at(atlas, atlas.mesh.V, f.vertex_normals, closest, o);
}

CoveredRange covered_range(const Eigen::VectorXd& values) {
  CoveredRange r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (Eigen::Index j = 0; j < values.size(); ++j) {
    const double v = values(j);
    if (std::isnan(v)) continue;
    if (r.count == 0 || v < r.min) r.min = v, r.argmin = j;
    if (r.count == 0 || v > r.max) r.max = v, r.argmax = j;
    sum += v;
    ++r.count;
  }
  if (r.count == 0) return {nan, nan, nan, -1, -1, 0};
  r.mean = sum / static_cast<double>(r.count);
  return r;
}

Atlas place_atlas(const Atlas& atlas, const Mesh& surface, const AtlasOptions& o, const MatrixX3d* start) {
  // The atlas mean moves onto the surface, so that deviations are read
  // along the mean's own normals in the surface's frame.
  Atlas moved = atlas;
  moved.mesh.V = start ? *start : register_cpd(atlas.mesh.V, surface.V, o.registration).moved;
  if (o.refine.max_iterations > 0) moved.mesh.V = refine_onto_surface(moved.mesh.V, surface, o.refine).moved;
  moved.features = {};  // the cached features belong to the unmoved mean
  return moved;
}

AtlasDeviation measure_against_atlas(const Atlas& atlas, const Mesh& surface_in, const AtlasOptions& o) {
  atlas_detail::check_member(surface_in, "the surface");
  const Mesh surface = atlas_detail::prepared_member(surface_in, o.member_decimation);
  return atlas_deviation(place_atlas(atlas, surface, o), surface, o);
}

}  // namespace cranio
