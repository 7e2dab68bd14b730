// Automatic head frame: 48 starting rotations -> coarse
// rigid CPD of each reference onto the scan -> poses ranked by overlap ->
// the best few refined point-to-surface -> mid-sagittal plane from the
// scan's mirror symmetry. Scan frame: unknown; reference frame: LPS, mm.
#include <cranio/compare.h>
#include <cranio/core/closest_point.h>
#include <cranio/core/error.h>
#include <cranio/core/mesh_info.h>
#include <cranio/core/parallel_for.h>
#include <cranio/core/point_samples.h>
#include <cranio/surface.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <iterator>
#include <limits>
#include <numbers>
#include <vector>

#include "anatomical_cues.h"
#include "mid_sagittal.h"

namespace cranio {
namespace {

double rotation_angle_deg(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

double angle_to_x_deg(const Eigen::Vector3d& n) {
  return std::acos(std::clamp(std::abs(n.normalized().x()), 0.0, 1.0)) * 180.0 / std::numbers::pi;
}

// RMS distance of the points (rows) from `centre`, mm.
double rms_radius_about(const MatrixX3d& points, const Eigen::Vector3d& centre) {
  return std::sqrt((points.rowwise() - centre.transpose()).rowwise().squaredNorm().mean());
}

// One side of a head pair: its points, a sample of them and its surface.
struct Side {
  const Mesh* mesh;
  MatrixX3d points, coarse, overlap;
  ClosestPoint closest;
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;
  double rms_radius = 0.0;      // about the centre, mm
  int closest_pair_normal = 2;  // the principal axis about which the other two spreads are nearest alike
  Side(const Mesh& m, const AutoFrameOptions& o)
      : mesh(&m),
        points(surface_points(m)),
        closest(m, static_cast<std::size_t>(std::max(o.refine.closest_point_candidates, 1))) {
    coarse = subsample(points, o.coarse_points);
    overlap = subsample(points, o.overlap_points);
    axes = principal_axes(points, &centre);
    const Eigen::Vector3d spread = ((points.rowwise() - centre.transpose()) * axes).colwise().squaredNorm();
    rms_radius = rms_radius_about(points, centre);
    closest_pair_normal = spread(1) / spread(0) > spread(2) / spread(1) ? 2 : 0;
  }
};

// The rotations to start from, scan -> reference: the 24 proper axis
// assignments of the principal axes (right for whole heads), then the same
// with the scan's axes turned 45 degrees about the axis whose other two
// spreads are nearest alike. Those two axes are then ill-defined: a long
// neck or a partial scan turns them anywhere in their plane, and the two
// sets together leave no start more than 22.5 degrees from it there.
std::vector<Similarity> starting_poses(const Side& scan, const Side& ref) {
  std::vector<Similarity> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  const Eigen::Matrix3d turned =
      scan.axes *
      Eigen::AngleAxisd(std::numbers::pi / 4.0, Eigen::Vector3d::Unit(scan.closest_pair_normal)).toRotationMatrix();
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& p : perms)
      for (int signs = 0; signs < 8; ++signs) {
        Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
        for (int k = 0; k < 3; ++k) P(p[k], k) = (signs >> k & 1) ? -1.0 : 1.0;
        const Eigen::Matrix3d R = ref.axes * P.transpose() * (pass == 0 ? scan.axes : turned).transpose();
        if (R.determinant() < 0) continue;
        Similarity s;
        s.R = R;
        s.t = ref.centre - R * scan.centre;
        out.push_back(s);
      }
  return out;
}

struct Overlap {
  double scan = 0.0, reference = 0.0, scan_median_mm = 0.0;
  [[nodiscard]] double score() const { return 0.5 * (scan + reference); }
};

// Distances of `from` (moved by T) to `to`'s surface; points beyond an open
// rim of `to` are never within reach. `unit` turns them into reference mm.
std::vector<double> surface_distances(const MatrixX3d& from, const Similarity& T, const ClosestPoint& to, double unit) {
  std::vector<double> d(static_cast<std::size_t>(from.rows()));
  for (Eigen::Index i = 0; i < from.rows(); ++i) {
    const Eigen::Vector3d p = T.apply(Eigen::Vector3d(from.row(i).transpose()));
    const ClosestPoint::Hit h = to.nearest(p);
    d[static_cast<std::size_t>(i)] =
        h.on_boundary ? std::numeric_limits<double>::infinity() : unit * (h.point - p).norm();
  }
  return d;
}

double share_within(const std::vector<double>& d, double limit) {
  return static_cast<double>(std::count_if(d.begin(), d.end(), [&](double x) { return x <= limit; })) /
         static_cast<double>(d.size());
}

// T: scan -> reference (with scale).
Overlap overlap(const Side& scan, const Side& ref, const Similarity& T, double limit_mm) {
  Overlap o;
  std::vector<double> ds = surface_distances(scan.overlap, T, ref.closest, 1.0);
  std::vector<double> dr = surface_distances(ref.overlap, T.inverse(), scan.closest, T.scale);
  o.scan = share_within(ds, limit_mm);
  o.reference = share_within(dr, limit_mm);
  std::nth_element(ds.begin(), ds.begin() + static_cast<long>(ds.size() / 2), ds.end());
  o.scan_median_mm = ds[ds.size() / 2];
  return o;
}

struct Pose {
  Similarity T;  // scan -> reference, with scale
  Overlap fit;
  int reference = 0;
  Eigen::Vector3d stretch = Eigen::Vector3d::Ones();  // of the reference along x, y, z (LPS) about its centre
  bool implausible = false;                           // dropped for its scale (score 0)
};

// Coarse rigid CPD of the reference onto the scan from `start` (scan ->
// reference); returns the fitted scan -> reference similarity.
Similarity coarse_fit(const Side& scan, const Side& ref, const Similarity& start, const AutoFrameOptions& o) {
  const Similarity back = start.inverse();
  const RegistrationResult rr = register_cpd(back.apply(ref.coarse), scan.coarse, o.coarse);
  return (rr.similarity * back).inverse();
}

// The best `count` poses at least distinct_deg apart, best first.
std::vector<Pose> distinct_best(std::vector<Pose> poses, int count, double distinct_deg) {
  std::sort(poses.begin(), poses.end(), [](const Pose& a, const Pose& b) { return a.fit.score() > b.fit.score(); });
  std::vector<Pose> out;
  for (const Pose& p : poses) {
    if (static_cast<int>(out.size()) >= count) break;
    const bool near = std::any_of(out.begin(), out.end(), [&](const Pose& q) {
      return q.reference == p.reference && rotation_angle_deg(q.T.R * p.T.R.transpose()) < distinct_deg;
    });
    if (!near) out.push_back(p);
  }
  return out;
}

Mesh stretched(const Mesh& m, const Eigen::Vector3d& centre, const Eigen::Vector3d& s) {
  Mesh out = m;
  out.V = ((m.V.rowwise() - centre.transpose()) * s.asDiagonal()).rowwise() + centre.transpose();
  return out;
}

// The stretch of the reference along its own axes (about `centre`) that
// best carries its surface onto the scan points `y` (already in its frame),
// by least squares per axis on the closest points of the current stretch
// `s`. Far points (over 3 median distances: another part of the body) are
// left out. The product is 1, as the similarity's scale keeps the size.
Eigen::Vector3d fitted_stretch(const MatrixX3d& y, const Side& current, const Eigen::Vector3d& centre,
                               const Eigen::Vector3d& s, double max_stretch) {
  std::vector<Eigen::Vector3d> g, q;
  std::vector<double> d;
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    const Eigen::Vector3d p = y.row(i).transpose();
    const ClosestPoint::Hit h = current.closest.nearest(p);
    if (h.on_boundary) continue;
    g.push_back((h.point - centre).cwiseQuotient(s));  // on the unstretched reference
    q.push_back(p - centre);
    d.push_back((h.point - p).norm());
  }
  if (g.size() < 100) return s;
  std::vector<double> sorted = d;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double far = 3.0 * std::max(sorted[sorted.size() / 2], 0.1);
  Eigen::Vector3d num = Eigen::Vector3d::Zero(), den = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (d[i] > far) continue;
    num += g[i].cwiseProduct(q[i]);
    den += g[i].cwiseProduct(g[i]);
  }
  Eigen::Vector3d out = num.cwiseQuotient(den.cwiseMax(1e-9));
  out /= std::cbrt(std::max(out.prod(), 1e-9));
  return out.cwiseMax(1.0 / (1.0 + max_stretch)).cwiseMin(1.0 + max_stretch);
}

// Point-to-surface refinement, alternated with the reference's stretch so
// that a head of other proportions (a longer, wider or taller vault, another
// face) still lies on it.
Pose refined(const Side& scan, const Side& ref, const Pose& p, int stretch_rounds, double reach_mm,
             const AutoFrameOptions& o) {
  const MatrixX3d points = subsample(scan.points, o.refine_points);
  Pose out = p;
  std::deque<Mesh> meshes;  // the stretched references; a Side points into its mesh
  std::deque<Side> sides;
  const Side* target = &ref;
  for (int round = 0;; ++round) {
    out.T = refine_onto_surface(out.T.apply(points), *target->mesh, target->closest, o.refine).similarity * out.T;
    if (round >= stretch_rounds) break;
    out.stretch = fitted_stretch(out.T.apply(points), *target, ref.centre, out.stretch, o.max_stretch);
    meshes.push_back(stretched(*ref.mesh, ref.centre, out.stretch));
    target = &sides.emplace_back(meshes.back(), o);
  }
  // The sizes' ratio bounds the scale either way (units need not be mm).
  const double expected = ref.rms_radius / std::max(scan.rms_radius, 1e-12);
  out.implausible = !(out.T.scale <= expected * o.max_scale_ratio && out.T.scale >= expected / o.max_scale_ratio);
  out.fit = out.implausible ? Overlap{} : overlap(scan, *target, out.T, reach_mm);
  return out;
}

std::string confidence(const FrameEstimate& e, const AutoFrameOptions& o) {
  if (!e.anatomy.agrees) return "low";  // the frame contradicts a decisive anatomical cue
  // A real reference fitted this closely defines the frame itself.
  const double symmetry = e.symmetry_applied ? e.symmetry_correction_deg : 0.0;
  if (e.fit_median_mm < o.high_fit_median_mm && symmetry < o.high_symmetry_deg && e.margin >= o.high_margin &&
      e.scan_overlap >= o.high_scan_overlap)
    return "high";
  if (e.fit_median_mm < o.medium_fit_median_mm && symmetry < o.medium_symmetry_deg && e.margin >= o.medium_margin)
    return "medium";
  return "low";
}

bool by_score(const Pose& a, const Pose& b) {
  return a.fit.score() > b.fit.score();
}

// The index of the best pose at least distinct_deg from poses[0] (sorted,
// best first); poses.size() when there is none.
std::size_t rival_of_best(const std::vector<Pose>& poses, double distinct_deg) {
  for (std::size_t i = 1; i < poses.size(); ++i)
    if (rotation_angle_deg(poses[i].T.R * poses[0].T.R.transpose()) >= distinct_deg) return i;
  return poses.size();
}

// Every reference's best coarse poses, refined; best first.
std::vector<Pose> refined_poses(const Side& scan, const std::deque<Side>& refs, const AutoFrameOptions& o,
                                FrameEstimate& diagnostics) {
  // Every start of every reference is independent: one per thread (the
  // fits inside run on one thread each), so the result does not depend on
  // the number of threads.
  std::vector<Pose> coarse;
  for (std::size_t r = 0; r < refs.size(); ++r)
    for (const Similarity& start : starting_poses(scan, refs[r])) {
      Pose p;
      p.reference = static_cast<int>(r);
      p.T = start;
      coarse.push_back(p);
    }
  diagnostics.starts = static_cast<int>(coarse.size());
  parallel_for(coarse.size(), [&](std::size_t i) {
    Pose& p = coarse[i];
    const Side& ref = refs[static_cast<std::size_t>(p.reference)];
    p.T = coarse_fit(scan, ref, p.T, o);
    p.fit = overlap(scan, ref, p.T, o.coarse_overlap_distance_mm);
  });
  std::vector<Pose> finals;
  for (std::size_t r = 0; r < refs.size(); ++r) {
    std::vector<Pose> own;
    std::copy_if(coarse.begin(), coarse.end(), std::back_inserter(own),
                 [&](const Pose& p) { return p.reference == static_cast<int>(r); });
    for (const Pose& p : distinct_best(own, o.refine_candidates, o.distinct_deg)) finals.push_back(p);
  }
  // One plain refinement each, ranked at the coarse reach: before the
  // stretch, a head of other proportions lies a few mm off even where the
  // pose is right (the CT phantom's long neck).
  parallel_for(finals.size(), [&](std::size_t i) {
    Pose& p = finals[i];
    p = refined(scan, refs[static_cast<std::size_t>(p.reference)], p, 0, o.coarse_overlap_distance_mm, o);
  });
  std::sort(finals.begin(), finals.end(), by_score);
  const std::size_t plain_rival = rival_of_best(finals, o.distinct_deg);
  parallel_for(finals.size(), [&](std::size_t i) {
    Pose& p = finals[i];
    const Side& ref = refs[static_cast<std::size_t>(p.reference)];
    if (static_cast<int>(i) < o.stretch_candidates || i == plain_rival)
      p = refined(scan, ref, p, o.stretch_rounds, o.overlap_distance_mm, o);
    else if (!p.implausible)
      p.fit = overlap(scan, ref, p.T, o.overlap_distance_mm);
  });
  std::sort(finals.begin(), finals.end(), by_score);
  diagnostics.implausible_poses =
      static_cast<int>(std::count_if(finals.begin(), finals.end(), [](const Pose& p) { return p.implausible; }));
  return finals;
}

FrameEstimate estimate_once(const Mesh& scan_mesh, const std::vector<const Mesh*>& references,
                            const compare_detail::Anatomy& anatomy, const AutoFrameOptions& o);

}  // namespace

FrameEstimate estimate_head_frame(const Mesh& scan_mesh, const std::vector<const Mesh*>& references,
                                  const AutoFrameOptions& o) {
  if (scan_mesh.V.rows() < 100 || scan_mesh.F.rows() < 100)
    throw InputError("automatic alignment needs surfaces with at least 100 vertices and faces");
  // The anatomy is read once, on the whole scan: a crop to the head may
  // cut through the nose.
  const compare_detail::Anatomy anatomy = compare_detail::read_anatomy(
      scan_mesh,
      ClosestPoint(scan_mesh, static_cast<std::size_t>(std::max(o.anatomy.mirror.refine.closest_point_candidates, 1))),
      o.anatomy);
  FrameEstimate first = estimate_once(scan_mesh, references, anatomy, o);
  if (!(first.scan_overlap < o.head_crop_below)) return first;
  // Much of the scan lies off the reference: estimate again on the part
  // around where the reference was fitted, which a body below the head no
  // longer outweighs. The reference's centre and size come back into the
  // scan's frame through the fitted pose and its scale.
  const MatrixX3d rp = surface_points(*references[static_cast<std::size_t>(first.reference)]);
  const Eigen::Vector3d centre = rp.colwise().mean().transpose();
  const double rms = rms_radius_about(rp, centre);
  const Eigen::Vector3d scan_centre = first.fit.inverse().apply(centre);
  const double radius = o.head_crop_radius * rms / first.fit.scale;
  const Mesh head = faces_within_ball(scan_mesh, scan_centre, radius);
  if (head.V.rows() < 100 || head.F.rows() < 100 || head.V.rows() == scan_mesh.V.rows()) return first;
  FrameEstimate second = estimate_once(head, references, anatomy, o);
  second.head_share = static_cast<double>(head.V.rows()) / static_cast<double>(scan_mesh.V.rows());
  second.starts += first.starts;
  if (second.anatomy.agrees != first.anatomy.agrees) return second.anatomy.agrees ? second : first;
  return second.score > first.score ? second : first;
}

namespace {

using compare_detail::Anatomy;

// Poses that may agree with the anatomy when the best fit does not: the
// best turned half a turn about each LPS axis (a face fitted upside down, a
// vault reversed), and each turned so that its x axis lies on the symmetry
// plane's normal; refined like the best.
std::vector<Pose> anatomical_alternatives(const Pose& best, const Side& scan, const std::deque<Side>& refs,
                                          const Anatomy& anatomy, const AutoFrameOptions& o) {
  const Side& ref = refs[static_cast<std::size_t>(best.reference)];
  std::vector<Pose> out;
  for (int axis = -1; axis < 3; ++axis) {
    Pose p = best;
    if (axis >= 0) {
      Similarity flip;
      flip.R = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      flip.t = ref.centre - flip.R * ref.centre;
      p.T = flip * p.T;
    }
    Eigen::Vector3d n = p.T.R * anatomy.plane.normal;  // in the reference's LPS
    if (n.x() < 0) n = -n;
    p.T = compare_detail::turn_about(ref.centre, n, Eigen::Vector3d::UnitX()) * p.T;
    out.push_back(p);
  }
  parallel_for(out.size(),
               [&](std::size_t i) { out[i] = refined(scan, ref, out[i], o.stretch_rounds, o.overlap_distance_mm, o); });
  return out;
}

// The pose the anatomy alone gives, onto every reference, refined: the
// nose's outward normal anterior, the dorsum's side superior, the plane's
// normal left (only with strong anatomy).
std::vector<Pose> anatomical_starts(const Side& scan, const std::deque<Side>& refs, const Anatomy& anatomy,
                                    const AutoFrameOptions& o) {
  const Eigen::Vector3d n = anatomy.plane.normal.normalized();
  Eigen::Vector3d anterior = anatomy.nose.outward - anatomy.nose.outward.dot(n) * n;
  Eigen::Vector3d superior = anatomy.nose.superior - anatomy.nose.superior.dot(n) * n;
  if (anterior.norm() < 1e-6 || superior.norm() < 1e-6) return {};
  anterior.normalize();
  superior = (superior - superior.dot(anterior) * anterior).normalized();
  Eigen::Matrix3d R;  // rows: the scan's directions of LPS x, y, z
  R.row(1) = -anterior.transpose();
  R.row(2) = superior.transpose();
  R.row(0) = R.row(1).cross(R.row(2));
  std::vector<Pose> out;
  for (std::size_t r = 0; r < refs.size(); ++r) {
    Pose p;
    p.reference = static_cast<int>(r);
    p.T.R = R;
    p.T.scale = refs[r].rms_radius / std::max(scan.rms_radius, 1e-12);
    p.T.t = refs[r].centre - p.T.scale * (R * scan.centre);
    out.push_back(p);
  }
  parallel_for(out.size(), [&](std::size_t i) {
    out[i] = refined(scan, refs[static_cast<std::size_t>(out[i].reference)], out[i], o.stretch_rounds,
                     o.overlap_distance_mm, o);
  });
  return out;
}

// Strong anatomy: a decisive plane, a nose and its dorsum. Poses that
// contradict it are then no rivals of the chosen one.
bool strong(const Anatomy& a, const AutoFrameOptions& o) {
  return a.checked && a.nose.found && a.plane.runner_up_ratio >= o.anatomy.min_symmetry_contrast &&
         a.nose.dorsum_contrast >= o.anatomy.min_dorsum_contrast;
}

struct Choice {
  Pose best, rival;  // rival: score 0 when every candidate agrees with the best
  bool overruled = false;
};

// The best pose that agrees with the anatomy (the best overall when none
// does), and its best distinct rival. A scan with a face (strong anatomy)
// takes its pose from a reference with a face where one agrees: a vault
// reference fits a face capture in any pitch.
Choice choose_pose(std::vector<Pose> poses, const Side& scan, const std::deque<Side>& refs, const Anatomy& anatomy,
                   const AutoFrameOptions& o) {
  const auto agrees = [&](const Pose& p) {
    return !p.implausible && compare_detail::anatomy_agreement(anatomy, p.T.R, o.anatomy).agrees;
  };
  const bool face = strong(anatomy, o);
  // Whether a reference has a face, by the face cut's own test (a brow,
  // then a nose below it, in the reference's LPS); found lazily: only a scan
  // with a face asks.
  std::vector<int> has_face(refs.size(), -1);
  const auto face_reference = [&](const Pose& p) {
    int& known = has_face[static_cast<std::size_t>(p.reference)];
    if (known < 0) known = face_cut(*refs[static_cast<std::size_t>(p.reference)].mesh, o.face_cut).face_found ? 1 : 0;
    return known == 1;
  };
  const Similarity fitted_best = poses.front().T;
  if (anatomy.checked && !agrees(poses.front())) {
    // The best pose of each reference, turned as the anatomy suggests.
    std::vector<Pose> extra;
    for (std::size_t r = 0; r < refs.size(); ++r) {
      const auto own = std::find_if(poses.begin(), poses.end(), [&](const Pose& p) {
        return p.reference == static_cast<int>(r) && !p.implausible;
      });
      if (own == poses.end() || agrees(*own)) continue;
      for (const Pose& p : anatomical_alternatives(*own, scan, refs, anatomy, o)) extra.push_back(p);
    }
    if (face)
      for (const Pose& p : anatomical_starts(scan, refs, anatomy, o)) extra.push_back(p);
    poses.insert(poses.end(), extra.begin(), extra.end());
    std::stable_sort(poses.begin(), poses.end(), by_score);
  }
  auto chosen = poses.end();
  if (face)
    chosen = std::find_if(poses.begin(), poses.end(), [&](const Pose& p) { return agrees(p) && face_reference(p); });
  if (chosen == poses.end()) chosen = std::find_if(poses.begin(), poses.end(), agrees);
  Choice c;
  c.best = chosen == poses.end() ? poses.front() : *chosen;
  c.overruled = rotation_angle_deg(c.best.T.R * fitted_best.R.transpose()) > 1.0;
  for (const Pose& p : poses)
    if ((!face || agrees(p)) && rotation_angle_deg(p.T.R * c.best.T.R.transpose()) >= o.distinct_deg) {
      c.rival = p;
      break;
    }
  return c;
}

// The frame turned so that the scan's symmetry plane is x = const, when the
// reference's own plane is that (a generated head). A real reference's lies
// off its axes (the bundled template's by 3-8 degrees, depending on the
// sampling): the frame is then the reference's, as fitted.
Similarity symmetry_corrected(const Mesh& scan_mesh, const Similarity& T, const Side& ref, const AutoFrameOptions& o,
                              FrameEstimate& out) {
  using namespace compare_detail;
  const MirrorPlane ms = mirror_plane(transformed(scan_mesh, T), o.mirror);
  const MirrorPlane mr = mirror_plane(*ref.mesh, o.mirror);
  out.symmetry_rms_mm = ms.rms_mm;
  out.symmetry_correction_deg = angle_to_x_deg(ms.normal);
  out.symmetry_applied = angle_to_x_deg(mr.normal) <= o.symmetric_reference_deg &&
                         out.symmetry_correction_deg < o.max_symmetry_correction_deg;
  return out.symmetry_applied ? turn_about(ms.centre, ms.normal, Eigen::Vector3d::UnitX()) * T : T;
}

FrameEstimate estimate_once(const Mesh& scan_mesh, const std::vector<const Mesh*>& references, const Anatomy& anatomy,
                            const AutoFrameOptions& o) {
  if (references.empty()) throw InputError("the automatic frame needs a reference head", {{}, {}, "--input-frame"});
  for (const Mesh* r : references)
    if (scan_mesh.V.rows() < 100 || scan_mesh.F.rows() < 100 || r->V.rows() < 100 || r->F.rows() < 100)
      throw InputError("automatic alignment needs surfaces with at least 100 vertices and faces");
  const Side scan(scan_mesh, o);
  std::deque<Side> refs;  // in place: a Side holds a search structure that does not move
  for (const Mesh* r : references) refs.emplace_back(*r, o);
  FrameEstimate out;
  const Choice choice = choose_pose(refined_poses(scan, refs, o, out), scan, refs, anatomy, o);
  const Pose& best = choice.best;
  const Pose& rival = choice.rival;
  out.reference = best.reference;
  out.scan_overlap = best.fit.scan;
  out.reference_overlap = best.fit.reference;
  out.score = best.fit.score();
  out.margin = best.fit.score() - rival.fit.score();
  out.alternative_deg = rival.fit.score() > 0 ? rotation_angle_deg(rival.T.R * best.T.R.transpose()) : 0.0;
  out.fit_median_mm = best.fit.scan_median_mm;
  out.reference_stretch = best.stretch;
  // Keep the scan's own size: only orientation and position come from the
  // reference (the centroid lands where the scaled fit put it).
  out.fit = best.T;
  Similarity T = best.T;
  const Eigen::Vector3d c_lps = T.apply(scan.centre);
  T.scale = 1.0;
  T.t = c_lps - T.R * scan.centre;
  if (o.refine_symmetry) T = symmetry_corrected(scan_mesh, T, refs[static_cast<std::size_t>(best.reference)], o, out);
  out.to_lps = T;
  out.anatomy = compare_detail::anatomy_agreement(anatomy, T.R, o.anatomy);
  out.anatomy.nose_tip = T.apply(anatomy.nose.point);
  out.anatomy.overruled_fit = choice.overruled;
  out.confidence = confidence(out, o);
  // The references' best fit contradicted the anatomy: the frame is the
  // anatomy's word against theirs. Strong anatomy (a decisive plane, a
  // nose and its dorsum) vouches for it, not highly; weaker anatomy not.
  if (choice.overruled)
    out.confidence = !strong(anatomy, o) ? "low" : out.confidence == "high" ? "medium" : out.confidence;
  return out;
}

}  // namespace

FrameEstimate estimate_head_frame(const Mesh& scan, const Mesh& reference, const AutoFrameOptions& o) {
  return estimate_head_frame(scan, std::vector<const Mesh*>{&reference}, o);
}

}  // namespace cranio
