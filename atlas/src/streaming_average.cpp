// The thesis's streaming average (Algorithm 1, formulas 4.3-4.5) with
// per-vertex Welford statistics and the convergence measures 4.6-4.9.
#include <cranio/atlas.h>
#include <cranio/core/closest_point.h>
#include <cranio/core/error.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "member.h"

namespace cranio {

using atlas_detail::check_member;
using atlas_detail::member_quality;
using atlas_detail::prepared_member;

Atlas start_atlas(const Mesh& first, const AtlasOptions& options) {
  check_member(first, "the first surface");
  Atlas a;
  a.mesh = prepared_member(first, options.template_decimation);
  a.members = 1;
  // The template itself is the first sample: offset 0 with weight 1.
  a.weight = Eigen::VectorXd::Ones(a.mesh.V.rows());
  a.offset_mean = Eigen::VectorXd::Zero(a.mesh.V.rows());
  a.offset_m2 = Eigen::VectorXd::Zero(a.mesh.V.rows());
  return a;
}

MergeMeasures merge_into_atlas(Atlas& atlas, const Mesh& member_in, const AtlasOptions& o) {
  const CpdOptions& reg = o.registration;
  const FeatureOptions& features = o.features;
  const auto t0 = std::chrono::steady_clock::now();
  check_member(member_in, "the surface");
  if (atlas.members < 1) throw InputError("the atlas has no template yet");
  Mesh member = prepared_member(member_in, o.member_decimation);

  // Thesis Algorithm 1: M_i is the source (GMM centroids), R the target.
  CpdOptions r = reg;
  r.posterior_points = o.correspondence == AtlasCorrespondence::Posterior;
  const auto t_reg = std::chrono::steady_clock::now();
  const RegistrationResult rr = register_cpd(member.V, atlas.mesh.V, r);
  const double registration_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_reg).count();
  const double angle =
      std::acos(std::clamp((rr.similarity.R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  if (reg.mode == CpdMode::Rigid && angle > o.max_rotation_deg)
    throw InputError("the surface had to be rotated by " + std::to_string(static_cast<int>(angle)) +
                         " degrees onto the atlas: it is not in the atlas's frame (patient LPS)",
                     {}, "export the surface in DICOM patient coordinates (LPS), or align it first");
  const MemberQuality quality = member_quality(atlas, rr.moved, rr.rms, reg.mode == CpdMode::Rigid ? angle : 0.0, o);
  if (o.quality.enabled && !quality.passed)
    throw QualityGateError(quality, "the surface did not land on the atlas mean: " + quality.failures,
                           {{}, {}, {}, "member"},
                           "check the surface's frame (--input-frame) and its face cut; a scan of another head "
                           "shape belongs in another bin. The limits are [atlas.quality]");
  member.V = rr.moved;

  const bool cached = atlas.features.H.size() == atlas.mesh.V.rows();
  const MeshFeatures before = cached ? atlas.features : compute_features(atlas.mesh, features);
  const int n = atlas.members + 1;
  const ClosestPoint closest(member, static_cast<std::size_t>(o.closest_point_candidates));
  Mesh next = atlas.mesh;
  const Eigen::Index nv = atlas.mesh.V.rows();
#pragma omp parallel for schedule(static)
  for (Eigen::Index j = 0; j < nv; ++j) {
    const Eigen::Vector3d R = atlas.mesh.V.row(j).transpose();
    Eigen::Vector3d x = R;
    switch (o.correspondence) {
      case AtlasCorrespondence::Argmax:
        x = member.V.row(rr.correspondence(j)).transpose();
        break;
      case AtlasCorrespondence::Posterior:
        x = rr.posterior_points.row(j).transpose();
        break;
      case AtlasCorrespondence::ClosestPoint:
        x = closest(R);
        break;
    }
    const double d = (x - R).norm();
    const double w = std::exp(-o.alpha * d);
    const double theta = w / n;                                   // thesis 4.4
    next.V.row(j) = ((1.0 - theta) * R + theta * x).transpose();  // thesis 4.3
    // Welford with weight w on the signed normal offset of this member.
    const double offset = (x - R).dot(before.vertex_normals.row(j).transpose());
    const double W = atlas.weight(j) + w;
    const double delta = offset - atlas.offset_mean(j);
    atlas.offset_mean(j) += (w / W) * delta;
    atlas.offset_m2(j) += w * delta * (offset - atlas.offset_mean(j));
    atlas.weight(j) = W;
  }
  next = smooth_mesh(next, o.smoothing);  // thesis 4.5 (or Taubin)
  if (o.average_size && reg.mode == CpdMode::Rigid && reg.estimate_scale && rr.similarity.scale > 0.0) {
    // The member's size relative to the atlas is 1 / s; average it in.
    const double f = (static_cast<double>(n) - 1.0) / n + 1.0 / (n * rr.similarity.scale);
    const Eigen::RowVector3d c = next.V.colwise().mean();
    next.V = ((next.V.rowwise() - c) * f).rowwise() + c;
  }
  const MeshFeatures after = compute_features(next, features);

  MergeMeasures m;
  m.members = n;
  for (Eigen::Index j = 0; j < nv; ++j) {
    m.d_coordinate += (next.V.row(j) - atlas.mesh.V.row(j)).norm();
    m.d_normal += std::acos(std::clamp(after.vertex_normals.row(j).dot(before.vertex_normals.row(j)), -1.0, 1.0));
    m.d_mean += std::abs(after.H(j) - before.H(j));
    m.d_gaussian += std::abs(after.K(j) - before.K(j));
  }
  m.d_coordinate /= static_cast<double>(nv);
  m.d_normal /= static_cast<double>(nv);
  m.d_mean /= static_cast<double>(nv);
  m.d_gaussian /= static_cast<double>(nv);
  m.registration_rms = rr.rms;
  m.registration_converged = rr.converged;
  m.registration_iterations = rr.iterations;
  m.member_pose = rr.similarity;
  m.quality = quality;
  atlas.mesh = std::move(next);
  atlas.features = after;
  atlas.members = n;
  atlas.member_rms.push_back(rr.rms);
  // The mean moved: a second-pass spread measured against the old one no
  // longer holds (measure_spread renews it).
  atlas.statistic = AtlasSpread::Streaming;
  atlas.spread_mm.resize(0);
  atlas.spread_bias_mm.resize(0);
  atlas.spread_count.resize(0);
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.registration_seconds = registration_seconds;
  return m;
}

}  // namespace cranio
