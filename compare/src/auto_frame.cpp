// Automatic head frame (issue 5, section 2): principal axes -> the proper
// axis assignment that best matches a reference head -> refined rigid CPD
// -> mid-sagittal plane from the scan's mirror symmetry.
#include <cranio/compare.h>
#include <cranio/core/error.h>
#include <cranio/core/mesh_info.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace cranio {
namespace {

MatrixX3d subsample(const MatrixX3d& V, int n) {
  if (V.rows() <= n) return V;
  MatrixX3d out(n, 3);
  const double step = static_cast<double>(V.rows()) / n;
  for (int i = 0; i < n; ++i) out.row(i) = V.row(static_cast<Eigen::Index>(i * step));
  return out;
}

}  // namespace

FrameEstimate estimate_head_frame(const Mesh& scan, const Mesh& reference, const AutoFrameOptions& o) {
  if (scan.V.rows() < 100 || reference.V.rows() < 100)
    throw InputError("automatic alignment needs meshes with at least 100 vertices");
  Eigen::Vector3d cs, cr;
  const Eigen::Matrix3d As = principal_axes(scan.V, &cs);
  const Eigen::Matrix3d Ar = principal_axes(reference.V, &cr);
  const MatrixX3d ref_coarse = subsample(reference.V, o.coarse_points);
  const MatrixX3d scan_coarse = subsample(scan.V, o.coarse_points);

  // The 24 proper rotations taking the scan's axes onto the reference's:
  // axis permutations and sign flips with determinant +1.
  std::vector<std::pair<double, Similarity>> scored;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  CpdOptions coarse;
  coarse.estimate_scale = true;
  coarse.max_iterations = o.coarse_max_iterations;
  coarse.tolerance = o.coarse_tolerance;
  coarse.anneal = false;
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k) P(p[k], k) = (signs >> k & 1) ? -1.0 : 1.0;
      const Eigen::Matrix3d R = Ar * P.transpose() * As.transpose();
      if (R.determinant() < 0) continue;
      Similarity start;
      start.R = R;
      start.t = cr - R * cs;
      const MatrixX3d moved = start.apply(scan_coarse);
      const RegistrationResult rr = register_cpd(moved, ref_coarse, coarse);
      const Similarity reg = rr.similarity;
      scored.emplace_back(rr.rms, reg * start);
    }
  std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  FrameEstimate out;
  out.best_coarse_rms = scored[0].first;
  out.second_coarse_rms = scored.size() > 1 ? scored[1].first : scored[0].first;

  CpdOptions fine;
  fine.estimate_scale = true;
  const MatrixX3d start_pts = scored[0].second.apply(scan.V);
  const RegistrationResult rr = register_cpd(start_pts, subsample(reference.V, o.fine_points), fine);
  Similarity T = rr.similarity * scored[0].second;
  {
    // Median match distance: robust to parts one surface has and the other
    // lacks (an open scan against a closed reference).
    std::vector<double> d(rr.match_distance.data(), rr.match_distance.data() + rr.match_distance.size());
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    out.fit_median_mm = d[d.size() / 2];
  }
  // Keep the scan's own size: only orientation and position come from the
  // reference (the centroid lands where the scaled fit put it).
  const Eigen::Vector3d c_lps = T.apply(cs);
  T.scale = 1.0;
  T.t = c_lps - T.R * cs;

  if (o.refine_symmetry) {
    // Mirror about the current sagittal plane (x = centre) and register onto
    // the unmirrored scan: R_m * S is then a reflection whose -1 eigenvector
    // is the true plane normal.
    const MatrixX3d P = T.apply(subsample(scan.V, o.symmetry_points));
    const Eigen::Vector3d c = P.colwise().mean().transpose();
    MatrixX3d M = P;
    M.col(0) = 2.0 * c.x() - M.col(0).array();
    CpdOptions sym;
    sym.estimate_scale = false;
    const RegistrationResult mr = register_cpd(M, P, sym);
    out.symmetry_rms_mm = mr.rms;
    Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
    S(0, 0) = -1.0;
    const Eigen::Matrix3d reflection = mr.similarity.R * S;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (reflection + reflection.transpose()));
    Eigen::Vector3d n = es.eigenvectors().col(0);  // eigenvalue -1
    if (n.x() < 0) n = -n;
    const double angle = std::acos(std::clamp(n.x(), -1.0, 1.0));
    out.symmetry_correction_deg = angle * 180.0 / std::numbers::pi;
    // Rotate n onto +x about the centre, when the correction is plausible.
    if (out.symmetry_correction_deg < o.max_symmetry_correction_deg) {
      const Eigen::Matrix3d Q = Eigen::Quaterniond::FromTwoVectors(n, Eigen::Vector3d::UnitX()).toRotationMatrix();
      Similarity fix;
      fix.R = Q;
      fix.t = c - Q * c;
      T = fix * T;
    }
  }
  out.to_lps = T;
  // The fit to the reference says whether the assignment is right; the
  // symmetry correction whether the mid-sagittal plane agrees with it.
  if (out.fit_median_mm < o.high_fit_median_mm && out.symmetry_correction_deg < o.high_symmetry_deg)
    out.confidence = "high";
  else if (out.fit_median_mm < o.medium_fit_median_mm && out.symmetry_correction_deg < o.medium_symmetry_deg)
    out.confidence = "medium";
  else
    out.confidence = "low";
  return out;
}

}  // namespace cranio
