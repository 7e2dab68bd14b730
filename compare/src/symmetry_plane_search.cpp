// Mirror-symmetry plane of a scan in any pose: every direction of a
// hemisphere is tried as the normal of a plane through the centroid, scored
// by how close the mirrored points fall to the surface; the best distinct
// few are refined by the robust mirror fit (mid_sagittal.cpp).
#include <cranio/core/parallel_for.h>
#include <cranio/core/point_samples.h>
#include <cranio/registration.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "anatomical_cues.h"
#include "mid_sagittal.h"

namespace cranio::compare_detail {
namespace {

// n directions spread evenly over the hemisphere z >= 0 (a Fibonacci
// lattice): a plane's normal and its negative are the same plane.
std::vector<Eigen::Vector3d> hemisphere(int n) {
  std::vector<Eigen::Vector3d> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = (i + 0.5) / n;
    const double r = std::sqrt(1.0 - z * z);
    out.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return out;
}

double angle_between_planes_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.dot(b)), 0.0, 1.0)) * 180.0 / std::numbers::pi;
}

struct Scored {
  Eigen::Vector3d normal;
  double score = 0.0;  // mean capped distance of the mirrored points, mm
};

// The plane through `centre` with this normal refined by the robust mirror
// fit: the scan is turned so that the normal is x, fitted, turned back.
SymmetryPlane refined_plane(const Mesh& scan, const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                            const MirrorPlaneOptions& o) {
  const Similarity turn = turn_about(centre, normal, Eigen::Vector3d::UnitX());
  const MirrorPlane ms = mirror_plane(transformed(scan, turn), o);
  SymmetryPlane p;
  p.normal = (turn.R.transpose() * ms.normal).normalized();
  p.centre = turn.inverse().apply(ms.plane_point);
  p.rms_mm = ms.rms_mm;
  return p;
}

}  // namespace

Similarity turn_about(const Eigen::Vector3d& centre, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Similarity fix;
  fix.R = Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
  fix.t = centre - fix.R * centre;
  return fix;
}

SymmetryPlane find_symmetry_plane(const Mesh& scan, const ClosestPoint& closest, const AnatomyOptions& o) {
  const MatrixX3d P = surface_points(scan);
  const Eigen::Vector3d c = P.colwise().mean().transpose();
  const double rms = std::sqrt((P.rowwise() - c.transpose()).rowwise().squaredNorm().mean());
  const double cap = o.symmetry_cap * rms;
  const MatrixX3d S = subsample(P, o.symmetry_points);
  std::vector<Scored> scored;
  for (const Eigen::Vector3d& n : hemisphere(o.symmetry_directions)) scored.push_back({n, 0.0});
  parallel_for(scored.size(), [&](std::size_t k) {
    const Eigen::Vector3d n = scored[k].normal;
    double sum = 0.0;
    for (Eigen::Index i = 0; i < S.rows(); ++i) {
      const Eigen::Vector3d p = S.row(i).transpose();
      const Eigen::Vector3d m = p - 2.0 * (p - c).dot(n) * n;
      sum += std::min((closest(m) - m).norm(), cap);
    }
    scored[k].score = sum / static_cast<double>(S.rows());
  });
  std::sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) { return a.score < b.score; });
  std::vector<Eigen::Vector3d> starts;
  double coarse_ratio = 0.0;
  for (const Scored& s : scored) {
    if (static_cast<int>(starts.size()) >= std::max(o.symmetry_candidates, 2)) break;
    const bool near = std::any_of(starts.begin(), starts.end(), [&](const Eigen::Vector3d& q) {
      return angle_between_planes_deg(q, s.normal) < o.symmetry_distinct_deg;
    });
    if (near) continue;
    if (starts.size() == 1) coarse_ratio = s.score / std::max(scored.front().score, 1e-9);
    starts.push_back(s.normal);
  }
  std::vector<SymmetryPlane> planes(starts.size());
  for (std::size_t k = 0; k < starts.size(); ++k) planes[k] = refined_plane(scan, c, starts[k], o.mirror);
  std::sort(planes.begin(), planes.end(),
            [](const SymmetryPlane& a, const SymmetryPlane& b) { return a.rms_mm < b.rms_mm; });
  SymmetryPlane best = planes.front();
  // A refined start may land on the best plane again: the runner-up is the
  // best plane distinct from it, else the coarse search's.
  best.runner_up_ratio = coarse_ratio;
  for (std::size_t k = 1; k < planes.size(); ++k)
    if (angle_between_planes_deg(planes[k].normal, best.normal) >= o.symmetry_distinct_deg) {
      best.runner_up_ratio = planes[k].rms_mm / std::max(best.rms_mm, 1e-9);
      break;
    }
  return best;
}

}  // namespace cranio::compare_detail
