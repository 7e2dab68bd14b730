// The thesis's streaming average (Algorithm 1, formulas 4.3-4.5) with
// per-vertex Welford statistics and the convergence measures 4.6-4.9.
#include <cranio/atlas.h>
#include <cranio/core/error.h>
#include <cranio/core/mesh_info.h>
#include <cmath>
#include <numbers>

#include <chrono>

#include <cranio/core/closest_point.h>

namespace cranio {
namespace {

Mesh prepared(const Mesh& m, int target_vertices) {
  Mesh out = m;
  if (target_vertices > 0 && out.V.rows() > target_vertices) {
    DecimationOptions d;
    d.target_vertices = target_vertices;
    out = decimate_mesh(out, d);
  }
  orient_outward(out);
  out.arrays.clear();
  out.colors.resize(0, 3);
  return out;
}

// Fewer vertices than this cannot carry an atlas's per-vertex statistics.
constexpr Eigen::Index kMinVertices = 100;

void check(const Mesh& m, const char* what) {
  if (m.F.rows() == 0 || m.V.rows() < kMinVertices)
    throw InputError(std::string(what) + " has too few vertices or no faces for an atlas", {{}, {}, {}, "member"});
  require_head_in_mm(m, "member");
}

}  // namespace

Eigen::VectorXd Atlas::std_mm() const {
  Eigen::VectorXd s(offset_m2.size());
  for (Eigen::Index v = 0; v < s.size(); ++v)
    s(v) = weight(v) > 0 ? std::sqrt(std::max(0.0, offset_m2(v) / weight(v))) : 0.0;
  return s;
}

Atlas start_atlas(const Mesh& first, const AtlasOptions& options) {
  check(first, "the first surface");
  Atlas a;
  a.mesh = prepared(first, options.template_vertices);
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
  check(member_in, "the surface");
  if (atlas.members < 1) throw InputError("the atlas has no template yet");
  Mesh member = prepared(member_in, o.member_vertices);

  // Thesis Algorithm 1: M_i is the source (GMM centroids), R the target.
  CpdOptions r = reg;
  r.posterior_points = o.correspondence == AtlasCorrespondence::Posterior;
  const RegistrationResult rr = register_cpd(member.V, atlas.mesh.V, r);
  if (reg.mode == CpdMode::Rigid) {
    const double angle =
        std::acos(std::clamp((rr.similarity.R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
    if (angle > o.max_rotation_deg)
      throw InputError("the surface had to be rotated by " + std::to_string(static_cast<int>(angle)) +
                           " degrees onto the atlas: it is not in the atlas's frame (patient LPS)",
                       {}, "export the surface in DICOM patient coordinates (LPS), or align it first");
  }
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
  atlas.mesh = std::move(next);
  atlas.features = after;
  atlas.members = n;
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

AtlasDeviation atlas_deviation(const Atlas& atlas, const Mesh& surface, const AtlasOptions& o) {
  const MeshFeatures f = compute_features(atlas.mesh, o.features);
  const ClosestPoint closest(surface, static_cast<std::size_t>(o.closest_point_candidates));
  const Eigen::VectorXd sd = atlas.std_mm();
  AtlasDeviation d;
  const Eigen::Index nv = atlas.mesh.V.rows();
  d.signed_distance_mm.resize(nv);
  d.z.resize(nv);
#pragma omp parallel for schedule(static)
  for (Eigen::Index j = 0; j < nv; ++j) {
    const Eigen::Vector3d R = atlas.mesh.V.row(j).transpose();
    const Eigen::Vector3d delta = closest(R) - R;
    const double s = delta.norm() * (delta.dot(f.vertex_normals.row(j).transpose()) < 0 ? -1.0 : 1.0);
    d.signed_distance_mm(j) = s;
    d.z(j) = s / std::max(sd(j), o.std_floor_mm);
  }
  return d;
}

Mesh atlas_to_mesh(const Atlas& a) {
  Mesh m = a.mesh;
  m.arrays["mean"] = a.mesh.V;
  m.arrays["std"] = a.std_mm();
  m.arrays["count"] = Eigen::VectorXd::Constant(a.mesh.V.rows(), a.members);
  m.arrays["weight"] = a.weight;
  m.arrays["offset_mean"] = a.offset_mean;
  m.arrays["offset_m2"] = a.offset_m2;
  if (a.features.H.size() == a.mesh.V.rows()) {
    m.arrays["Normals"] = a.features.vertex_normals;
    m.arrays["H"] = a.features.H;
    m.arrays["K"] = a.features.K;
  }
  return m;
}

Atlas atlas_from_mesh(const Mesh& mesh, int members) {
  Atlas a;
  a.mesh = mesh;
  a.mesh.arrays.clear();
  a.mesh.colors.resize(0, 3);
  a.members = members;
  auto get = [&](const char* name) {
    const auto it = mesh.arrays.find(name);
    if (it == mesh.arrays.end() || it->second.rows() != mesh.V.rows())
      throw InputError(std::string("atlas mesh lacks the per-vertex array \"") + name + "\"");
    return Eigen::VectorXd(it->second.col(0));
  };
  a.weight = get("weight");
  a.offset_mean = get("offset_mean");
  a.offset_m2 = get("offset_m2");
  const auto n = mesh.arrays.find("Normals"), h = mesh.arrays.find("H"), k = mesh.arrays.find("K");
  if (n != mesh.arrays.end() && h != mesh.arrays.end() && k != mesh.arrays.end() && n->second.cols() == 3 &&
      h->second.rows() == mesh.V.rows()) {
    a.features.vertex_normals = n->second;
    a.features.H = h->second.col(0);
    a.features.K = k->second.col(0);
  }
  return a;
}

}  // namespace cranio
