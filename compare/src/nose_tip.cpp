// The nose tip on the mid-sagittal profile of a scan in any pose, and the
// side of its dorsum. The profile is the strip of vertices within
// profile_band_mm of the symmetry plane, in the plane's 2-D coordinates.
// A point's prominence at radius r: how far the profile at distance r
// recedes behind it along its outward normal, the lesser of its two sides,
// over r. A vault's crown stands out about r / 2R; the nose tip, flanked by
// the nasion and the upper lip, far more. Below the tip the columella drops
// to the lip within a short way; above, the dorsum recedes slowly: at a
// short radius the superior side has receded less.
#include <cranio/core/kd_tree.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <vector>

#include "anatomical_cues.h"

namespace cranio::compare_detail {
namespace {

// Area-weighted vertex normals, turned to point away from the centroid on
// the whole (a face capture's faces may wind either way).
MatrixX3d outward_vertex_normals(const Mesh& m) {
  MatrixX3d N = MatrixX3d::Zero(m.V.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();  // twice the area, along the normal
    for (int k = 0; k < 3; ++k) N.row(m.F(f, k)) += n;
  }
  const Eigen::RowVector3d centre = m.V.colwise().mean();
  const double outward = ((m.V.rowwise() - centre).cwiseProduct(N)).sum();
  if (outward < 0) N = -N;
  return N;
}

// Each vertex's distance to the nearest vertex of an open rim or a crease
// (infinite when there is none): the profile must not be probed across
// them, where a capture's cut edge or a closed cut below the neck stands
// out as much as a nose. A crease: an edge whose two faces' normals differ
// by more than crease_deg. A rim: open edges joined into a boundary at
// least min_rim_mm long.
Eigen::VectorXd rim_distance(const Mesh& m, double crease_deg, double min_rim_mm) {
  std::map<std::pair<int, int>, std::vector<int>> faces_of;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = m.F(f, k), b = m.F(f, (k + 1) % 3);
      faces_of[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(f));
    }
  const auto normal = [&](int f) {
    const Eigen::Vector3d a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    return Eigen::Vector3d((b - a).cross(c - a).normalized());
  };
  const double crease_cos = std::cos(crease_deg * std::numbers::pi / 180.0);
  // Open edges joined into rims (union-find over their vertices): a small
  // hole (a scan's noise, an MRI skin's pinholes) is no rim.
  std::vector<int> parent(static_cast<std::size_t>(m.V.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v)
      v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  std::vector<std::pair<int, int>> open;
  std::vector<int> rim;
  for (const auto& [edge, faces] : faces_of) {
    if (faces.size() == 1) {
      open.push_back(edge);
      parent[static_cast<std::size_t>(root(edge.first))] = root(edge.second);
    } else if (faces.size() == 2 && normal(faces[0]).dot(normal(faces[1])) < crease_cos) {
      rim.push_back(edge.first);
      rim.push_back(edge.second);
    }
  }
  std::map<int, double> length;
  for (const auto& [a, b] : open) length[root(a)] += (m.V.row(a) - m.V.row(b)).norm();
  for (const auto& [a, b] : open)
    if (length[root(a)] >= min_rim_mm) {
      rim.push_back(a);
      rim.push_back(b);
    }
  Eigen::VectorXd out = Eigen::VectorXd::Constant(m.V.rows(), std::numeric_limits<double>::infinity());
  if (rim.empty()) return out;
  MatrixX3d points(static_cast<Eigen::Index>(rim.size()), 3);
  for (std::size_t k = 0; k < rim.size(); ++k) points.row(static_cast<Eigen::Index>(k)) = m.V.row(rim[k]);
  const KdTree tree(points);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) out(i) = std::sqrt(tree.nearest(m.V.row(i).data()).second);
  return out;
}

double mean_edge_length(const Mesh& m) {
  double sum = 0.0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) sum += (m.V.row(m.F(f, k)) - m.V.row(m.F(f, (k + 1) % 3))).norm();
  return m.F.rows() > 0 ? sum / (3.0 * static_cast<double>(m.F.rows())) : 0.0;
}

struct Profile {
  MatrixX3d xy;                    // 2-D points (z = 0), mm
  std::vector<Eigen::Vector2d> u;  // outward unit normals in the plane
  std::vector<Eigen::Index> vertex;
  std::vector<double> rim;  // distance to the nearest open rim or crease, mm
};

// The profile points seen from outside: a point with more profile ahead of
// it along its outward normal lies on an inner layer (a second surface, a
// part of the body inside another's outline) and would stand out falsely
// against the outer skin around it.
Profile outer_contour(const Profile& p, double step) {
  if (p.xy.rows() == 0) return p;
  const KdTree tree(p.xy);
  const Eigen::Vector2d lo = p.xy.leftCols<2>().colwise().minCoeff().transpose();
  const Eigen::Vector2d hi = p.xy.leftCols<2>().colwise().maxCoeff().transpose();
  const double reach = (hi - lo).norm();
  std::vector<std::pair<unsigned, double>> hits;
  Profile out;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < p.xy.rows(); ++i) {
    const Eigen::Vector2d q = p.xy.row(i).head<2>().transpose();
    const Eigen::Vector2d u = p.u[static_cast<std::size_t>(i)];
    bool occluded = false;
    for (double s = 3.0 * step; s <= reach && !occluded; s += step) {
      const Eigen::Vector2d x = q + s * u;
      const double at[3] = {x.x(), x.y(), 0.0};
      hits.clear();
      tree.radius(at, step * step, hits);
      occluded = !hits.empty();
    }
    if (!occluded) kept.push_back(i);
  }
  out.xy = MatrixX3d::Zero(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const auto i = kept[k];
    out.xy.row(static_cast<Eigen::Index>(k)) = p.xy.row(i);
    out.u.push_back(p.u[static_cast<std::size_t>(i)]);
    out.vertex.push_back(p.vertex[static_cast<std::size_t>(i)]);
    out.rim.push_back(p.rim[static_cast<std::size_t>(i)]);
  }
  return out;
}

Profile mid_sagittal_profile(const Mesh& m, const SymmetryPlane& plane, const Eigen::Vector3d& e1,
                             const Eigen::Vector3d& e2, double band, double crease_deg, double min_rim_mm) {
  const MatrixX3d N = outward_vertex_normals(m);
  const Eigen::VectorXd rim = rim_distance(m, crease_deg, min_rim_mm);
  std::vector<Eigen::Vector2d> pts;
  Profile p;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::Vector3d d = m.V.row(i).transpose() - plane.centre;
    if (std::abs(d.dot(plane.normal)) > band) continue;
    const Eigen::Vector3d n = N.row(i).transpose();
    const Eigen::Vector2d u(n.dot(e1), n.dot(e2));
    // The surface must cross the plane steeply for the strip to be a profile.
    if (n.norm() <= 0 || u.norm() < 0.5 * n.norm()) continue;
    pts.emplace_back(d.dot(e1), d.dot(e2));
    p.u.push_back(u.normalized());
    p.vertex.push_back(i);
    p.rim.push_back(rim(i));
  }
  p.xy = MatrixX3d::Zero(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t k = 0; k < pts.size(); ++k) p.xy.row(static_cast<Eigen::Index>(k)).head<2>() = pts[k].transpose();
  return outer_contour(p, band);
}

struct Sides {
  double ahead = 0.0, behind = 0.0;  // median recession on the +t and -t sides, mm
  bool valid = false;
};

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Recession of the profile at distance r (0.8r..1.2r) from point i, per side.
Sides recession(const Profile& p, const KdTree& tree, Eigen::Index i, double r,
                std::vector<std::pair<unsigned, double>>& scratch) {
  const Eigen::Vector2d q = p.xy.row(i).head<2>().transpose();
  const Eigen::Vector2d u = p.u[static_cast<std::size_t>(i)];
  const Eigen::Vector2d t(-u.y(), u.x());
  const double query[3] = {q.x(), q.y(), 0.0};
  scratch.clear();
  tree.radius(query, 1.44 * r * r, scratch);
  std::vector<double> plus, minus;
  for (const auto& [j, d2] : scratch) {
    if (d2 < 0.64 * r * r) continue;
    const Eigen::Vector2d w = p.xy.row(j).head<2>().transpose() - q;
    (w.dot(t) > 0 ? plus : minus).push_back(-w.dot(u));
  }
  Sides s;
  if (plus.size() < 2 || minus.size() < 2) return s;
  s.ahead = median(plus);
  s.behind = median(minus);
  s.valid = true;
  return s;
}

// The mean direction from `tip` to the profile at distance r (0.8r..1.2r) on
// the side `side` points to; zero when that side has no points there.
Eigen::Vector2d side_direction(const Profile& p, const KdTree& tree, const Eigen::Vector2d& tip,
                               const Eigen::Vector2d& side, double r,
                               std::vector<std::pair<unsigned, double>>& scratch) {
  const double query[3] = {tip.x(), tip.y(), 0.0};
  scratch.clear();
  tree.radius(query, 1.44 * r * r, scratch);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& [j, d2] : scratch) {
    if (d2 < 0.64 * r * r) continue;
    const Eigen::Vector2d w = p.xy.row(j).head<2>().transpose() - tip;
    if (w.dot(side) > 0) sum += w.normalized();
  }
  return sum.norm() > 0 ? Eigen::Vector2d(sum.normalized()) : Eigen::Vector2d::Zero();
}

}  // namespace

NoseTip find_nose_tip(const Mesh& scan, const SymmetryPlane& plane, const AnatomyOptions& o) {
  NoseTip out;
  Eigen::Vector3d e1 = plane.normal.unitOrthogonal();
  const Eigen::Vector3d e2 = plane.normal.cross(e1).normalized();
  // The strip must hold the profile of a coarse mesh too (a laser scan's
  // 5 mm edges).
  const double band = std::max(o.profile_band_mm, 0.75 * mean_edge_length(scan));
  const Profile p = mid_sagittal_profile(scan, plane, e1, e2, band, o.crease_deg, o.min_rim_mm);
  if (p.xy.rows() < 20) return out;
  const KdTree tree(p.xy);
  std::vector<std::pair<unsigned, double>> scratch;
  // Lengths on the face scale with the head's width along the plane's
  // normal: an infant's nose is as much smaller as its head (a real head
  // at 0.55 times its size was not found with the adult radii).
  const Eigen::VectorXd across = (scan.V.rowwise() - plane.centre.transpose()) * plane.normal;
  const double scale = (across.maxCoeff() - across.minCoeff()) / o.dorsum_reference_width_mm;
  std::vector<double> prominence(static_cast<std::size_t>(p.xy.rows()), 0.0);
  const int steps = std::max(o.nose_radius_steps, 1);
  for (Eigen::Index i = 0; i < p.xy.rows(); ++i)
    for (int k = 0; k < steps; ++k) {
      const double r =
          scale * (steps == 1 ? o.nose_radius_min_mm
                              : o.nose_radius_min_mm + (o.nose_radius_max_mm - o.nose_radius_min_mm) * k / (steps - 1));
      if (p.rim[static_cast<std::size_t>(i)] < std::min(r, o.rim_clearance_mm)) continue;
      const Sides s = recession(p, tree, i, r, scratch);
      if (s.valid)
        prominence[static_cast<std::size_t>(i)] =
            std::max(prominence[static_cast<std::size_t>(i)], std::min(s.ahead, s.behind) / r);
    }
  const auto top = std::max_element(prominence.begin(), prominence.end());
  if (*top <= 0) return out;
  const auto best = static_cast<Eigen::Index>(top - prominence.begin());
  out.prominence = *top;
  // The nose stands out alone: the best point far from it (the chin, the
  // crown of a vault, which stands out about as much everywhere) less so.
  double rival = 0.0;
  for (Eigen::Index i = 0; i < p.xy.rows(); ++i)
    if ((p.xy.row(i) - p.xy.row(best)).norm() > o.nose_isolation_mm * scale)
      rival = std::max(rival, prominence[static_cast<std::size_t>(i)]);
  out.isolation = out.prominence / std::max(rival, 1e-3);
  out.found = out.prominence >= o.min_nose_prominence && out.isolation >= o.min_nose_isolation;
  out.point = scan.V.row(p.vertex[static_cast<std::size_t>(best)]).transpose();
  const Eigen::Vector2d u = p.u[static_cast<std::size_t>(best)];
  out.outward = (u.x() * e1 + u.y() * e2).normalized();
  const Eigen::Vector3d t = -u.y() * e1 + u.x() * e2;
  const Eigen::Vector2d t2(-u.y(), u.x());
  // Beyond the nose, the profile below the tip runs down the lips and chin
  // about as deep as the subnasale, while above it the dorsum goes on
  // receding to the nasion: over a window of distances from the tip the
  // superior side's depth grows faster. The window scales with the head's
  // width along the plane's normal.
  const Eigen::Vector2d tip = p.xy.row(best).head<2>().transpose();
  const double near = o.dorsum_from_mm * scale, far = o.dorsum_to_mm * scale;
  const auto slope = [&](double sign) {
    const Eigen::Vector2d a = side_direction(p, tree, tip, t2 * sign, near, scratch);
    const Eigen::Vector2d b = side_direction(p, tree, tip, t2 * sign, far, scratch);
    if (a.isZero() || b.isZero()) return std::numeric_limits<double>::quiet_NaN();
    return (-b.dot(u) * far + a.dot(u) * near) / (far - near);
  };
  const double plus = slope(1.0), minus = slope(-1.0);
  if (!std::isfinite(plus) || !std::isfinite(minus)) return out;
  out.dorsum_contrast = std::abs(plus - minus);
  out.superior = (plus > minus ? t : Eigen::Vector3d(-t)).normalized();
  return out;
}

}  // namespace cranio::compare_detail
