// JSON (and text) forms of stage results: the --json summaries and metrics.json.
#include <cranio/pipeline.h>

#include "outputs.h"

#include <cmath>
#include <cstdio>

#include <sstream>

namespace cranio {

nlohmann::json registration_json(const RegistrationResult& r) {
  nlohmann::json j;
  auto rows = [](const auto& M) {
    nlohmann::json out = nlohmann::json::array();
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index k = 0; k < M.cols(); ++k) row.push_back(M(i, k));
      out.push_back(row);
    }
    return out;
  };
  j["mode"] = mode_name(r.mode);
  j["transform"] = rows(r.transform);
  const Eigen::Vector3d t = r.transform.topRightCorner<3, 1>();
  j["translation"] = {t.x(), t.y(), t.z()};
  if (r.mode == CpdMode::Rigid) {
    j["rotation"] = rows(r.similarity.R);
    j["scale"] = r.similarity.scale;
  }
  j["sigma2"] = r.sigma2;
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["stop_reason"] = r.stop_reason;
  j["seconds"] = r.seconds;
  j["rms"] = r.rms;
  // Per resolution level, coarse to fine: what each stage did and why it
  // stopped (with several starts, the first level names the winner).
  j["levels"] = nlohmann::json::array();
  for (const CpdLevel& l : r.levels)
    j["levels"].push_back({{"stage", l.stage},
                           {"fixed_points", l.fixed_points},
                           {"moving_points", l.moving_points},
                           {"iterations", l.iterations},
                           {"sigma2", l.sigma2},
                           {"seconds", l.seconds},
                           {"stop_reason", l.stop_reason}});
  return j;
}

nlohmann::json mesh_info_json(const MeshInfo& info) {
  nlohmann::json j;
  j["vertices"] = info.vertices;
  j["faces"] = info.faces;
  j["components"] = info.components;
  j["boundary_edges"] = info.boundary_edges;
  j["non_manifold_edges"] = info.non_manifold_edges;
  j["degenerate_faces"] = info.degenerate_faces;
  j["isolated_vertices"] = info.isolated_vertices;
  j["inconsistent_edges"] = info.inconsistent_edges;
  j["edges"] = info.edges;
  j["closed"] = info.closed();
  j["area_mm2"] = info.area_mm2;
  j["volume_mm3"] = info.volume_mm3 ? nlohmann::json(*info.volume_mm3) : nlohmann::json(nullptr);
  j["mean_edge_length_mm"] = info.mean_edge_length_mm;
  j["bbox"] = {{"min", {info.bbox_min.x(), info.bbox_min.y(), info.bbox_min.z()}},
               {"max", {info.bbox_max.x(), info.bbox_max.y(), info.bbox_max.z()}}};
  return j;
}

std::string mesh_info_text(const MeshInfo& info) {
  std::ostringstream s;
  s.precision(6);
  const Eigen::Vector3d ext = info.bbox_max - info.bbox_min;
  s << "  vertices            " << info.vertices << "\n"
    << "  faces               " << info.faces << "\n"
    << "  components          " << info.components << "\n"
    << "  boundary edges      " << info.boundary_edges << "\n"
    << "  non-manifold edges  " << info.non_manifold_edges << "\n"
    << "  degenerate faces    " << info.degenerate_faces << "\n"
    << "  isolated vertices   " << info.isolated_vertices << "\n"
    << "  inconsistent edges  " << info.inconsistent_edges << "\n"
    << "  area                " << info.area_mm2 << " mm^2\n"
    << "  volume              " << (info.volume_mm3 ? std::to_string(*info.volume_mm3) + " mm^3" : "- (open mesh)")
    << "\n"
    << "  bounding box        [" << info.bbox_min.x() << ", " << info.bbox_min.y() << ", " << info.bbox_min.z()
    << "] .. [" << info.bbox_max.x() << ", " << info.bbox_max.y() << ", " << info.bbox_max.z() << "] mm\n"
    << "  extent              " << ext.x() << " x " << ext.y() << " x " << ext.z() << " mm\n"
    << "  mean edge length    " << info.mean_edge_length_mm << " mm\n";
  return s.str();
}

nlohmann::json merge_measures_json(const MergeMeasures& m) {
  return {{"members", m.members},
          {"d_coordinate_mm", m.d_coordinate},
          {"d_normal_rad", m.d_normal},
          {"d_mean_curvature", m.d_mean},
          {"d_gaussian_curvature", m.d_gaussian},
          {"registration_rms_mm", m.registration_rms},
          {"registration_converged", m.registration_converged},
          {"registration_iterations", m.registration_iterations},
          {"quality", member_quality_json(m.quality)},
          {"seconds", m.seconds}};
}

nlohmann::json member_quality_json(const MemberQuality& q) {
  return {{"passed", q.passed},
          {"rms_mm", q.rms_mm},
          {"rms_limit_mm", q.rms_limit_mm},
          {"bin_median_rms_mm", pipeline_detail::finite_or_null(q.bin_median_rms_mm)},
          {"overlap", q.overlap},
          {"overlap_distance_mm", q.overlap_distance_mm},
          {"rotation_deg", q.rotation_deg},
          {"failures", q.failures}};
}

namespace {

nlohmann::json similarity_json(const Similarity& T) {
  const Eigen::Matrix3d& R = T.R;
  return {{"scale", T.scale},
          {"rotation", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
          {"translation", {T.t.x(), T.t.y(), T.t.z()}}};
}

}  // namespace

nlohmann::json input_frame_json(const InputFrame& f) {
  nlohmann::json j = {{"method", f.method}, {"confidence", f.confidence}, {"to_lps", similarity_json(f.to_lps)}};
  if (f.method == "code") j["code"] = f.code;
  if (f.estimate) j["auto"] = frame_estimate_json(*f.estimate);
  if (f.landmarks) {
    const LandmarkFrame& l = *f.landmarks;
    j["landmarks"] = {
        {"definition", l.definition},
        {"used", l.used},
        {"surface_median_mm", std::isnan(l.surface_median_mm) ? nlohmann::json() : nlohmann::json(l.surface_median_mm)},
        {"file_coordinates", f.landmark_coordinates}};
  }
  return j;
}

std::string frame_fit_text(const FrameEstimate& e) {
  if (!std::isfinite(e.fit_median_mm)) return "most of the scan lies off the reference";
  char buf[64];
  std::snprintf(buf, sizeof buf, "fit median %.1f mm", e.fit_median_mm);
  return buf;
}

std::string input_frame_text(const InputFrame& f) {
  char buf[160];
  if (f.method == "auto") {
    std::snprintf(buf, sizeof buf, "auto, confidence %s (%s, symmetry correction %.1f deg)", f.confidence.c_str(),
                  frame_fit_text(*f.estimate).c_str(), f.estimate->symmetry_correction_deg);
    return buf;
  }
  if (f.method == "landmarks") {
    const char* def = f.landmarks->definition == "frankfurt" ? "Frankfurt horizontal" : "head-length line";
    std::snprintf(buf, sizeof buf, "landmarks, %s (%zu landmarks, median %.1f mm from the surface)", def,
                  f.landmarks->used.size(), f.landmarks->surface_median_mm);
    return buf;
  }
  return "declared " + f.code;
}

nlohmann::json frame_estimate_json(const FrameEstimate& e) {
  return {{"confidence", e.confidence},
          {"fit_median_mm", e.fit_median_mm},
          {"reference", e.reference},
          {"reference_stretch", {e.reference_stretch.x(), e.reference_stretch.y(), e.reference_stretch.z()}},
          {"scan_overlap", e.scan_overlap},
          {"reference_overlap", e.reference_overlap},
          {"score", e.score},
          {"margin", e.margin},
          {"alternative_deg", e.alternative_deg},
          {"starts", e.starts},
          {"implausible_poses", e.implausible_poses},
          {"head_share", e.head_share},
          {"symmetry_rms_mm", e.symmetry_rms_mm},
          {"symmetry_correction_deg", e.symmetry_correction_deg},
          {"symmetry_applied", e.symmetry_applied},
          {"anatomy", anatomy_json(e.anatomy)},
          {"to_lps", similarity_json(e.to_lps)}};
}

nlohmann::json anatomy_json(const AnatomyEvidence& a) {
  if (!a.checked) return nullptr;
  return {{"symmetry_rms_mm", a.symmetry_rms_mm},
          {"symmetry_contrast", a.symmetry_contrast},
          {"plane_decisive", a.plane_decisive},
          {"lateral_deg", a.lateral_deg},
          {"nose_found", a.nose_found},
          {"nose_prominence", a.nose_prominence},
          {"nose_isolation", a.nose_isolation},
          {"dorsum_contrast", a.dorsum_contrast},
          {"dorsum_decisive", a.dorsum_decisive},
          {"nose_anterior_deg", a.nose_anterior_deg},
          {"agrees", a.agrees},
          {"overruled_fit", a.overruled_fit}};
}

std::string anatomy_text(const AnatomyEvidence& a) {
  if (!a.checked) return {};
  if (!a.agrees) return "; the frame contradicts the head's own anatomy (symmetry plane, nose)";
  if (a.overruled_fit) return "; the references fitted best in a pose the head's anatomy contradicts";
  return {};
}

}  // namespace cranio
