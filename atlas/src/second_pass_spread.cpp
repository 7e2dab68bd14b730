// The second pass over an atlas's members: each measured against the
// current mean as a patient would be, giving an unbiased per-vertex spread
// (docs/atlas.md, "Why the streaming spread is low").
#include <cranio/atlas.h>
#include <cranio/core/error.h>
#include <cranio/core/parallel_for.h>

#include <cmath>

#include "deviation.h"
#include "member.h"

namespace cranio {
namespace {

// One member against the mean: placed from its pose (the last pass's, or
// the merge's), refined, measured; `pose` becomes the refined one. No new
// registration, and the same pose whatever the member's own orientation.
Eigen::VectorXd member_deviation(const Atlas& atlas, const Mesh& m, Similarity& pose, const MatrixX3d& normals,
                                 const AtlasOptions& o) {
  atlas_detail::check_member(m, "a member surface");
  const ClosestPoint closest(m, static_cast<std::size_t>(o.closest_point_candidates));
  MatrixX3d V = pose.inverse().apply(atlas.mesh.V);
  if (o.refine.max_iterations > 0) V = refine_onto_surface(V, m, closest, o.refine).moved;
  // The refined pose, member -> atlas (exact: V is a similarity of the mean).
  pose = fit_similarity(V, atlas.mesh.V);
  // Normals move with the inverse's rotation R^T; as rows, n^T R.
  return atlas_detail::deviation_at(atlas, V, normals * pose.R, closest, o).signed_distance_mm;
}

}  // namespace

void measure_spread(Atlas& atlas, const std::vector<Mesh>& members, std::vector<Similarity>& poses,
                    const AtlasOptions& o) {
  if (static_cast<int>(members.size()) != atlas.members || poses.size() != members.size())
    throw InputError("the second pass needs every member of the atlas and its pose: " + std::to_string(members.size()) +
                     " surfaces and " + std::to_string(poses.size()) + " poses for " + std::to_string(atlas.members) +
                     " members");
  const Eigen::Index nv = atlas.mesh.V.rows();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(nv), sum2 = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd count = Eigen::VectorXd::Zero(nv);
  // The mean's normals, once: a placed mean's are these rotated.
  const MatrixX3d normals = atlas.features.vertex_normals.rows() == nv
                                ? atlas.features.vertex_normals
                                : compute_features(atlas.mesh, o.features).vertex_normals;
  // Members are independent: one per thread (the loops inside run serially
  // there), sums in member order.
  const auto n = static_cast<long>(members.size());
  Eigen::MatrixXd D(nv, n);
  parallel_for(members.size(), [&](std::size_t i) {
    D.col(static_cast<Eigen::Index>(i)) = member_deviation(atlas, members[i], poses[i], normals, o);
  });
  for (long i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < nv; ++j) {
      const double d = D(j, i);
      if (std::isnan(d)) continue;  // this member does not cover the vertex
      sum(j) += d;
      sum2(j) += d * d;
      count(j) += 1.0;
    }
  // The second moment about the mean itself, not about the members' own
  // average: z measures a subject against the mean, so whatever offset the
  // mean has from its members (smoothing, the e^(-alpha d) weights) belongs
  // in the spread. c - 1: the mean was fitted to these same members.
  atlas.spread_mm.resize(nv);
  atlas.spread_bias_mm.resize(nv);
  for (Eigen::Index j = 0; j < nv; ++j) {
    atlas.spread_mm(j) = count(j) > 1.0 ? std::sqrt(sum2(j) / (count(j) - 1.0)) : 0.0;
    atlas.spread_bias_mm(j) = count(j) > 0.0 ? sum(j) / count(j) : 0.0;
  }
  atlas.spread_count = count;
  atlas.statistic = AtlasSpread::SecondPass;
}

}  // namespace cranio
