// Cephalic index, CVAI, head circumference and cranial volume from an axial
// cross-section of the head surface (head frame: x left, y superior,
// z anterior).
#include <cranio/compare.h>
#include <cranio/core/error.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

namespace cranio {
namespace {

struct Segment {
  Eigen::Vector2d a, b;  // (x, z) in the plane
};

// Intersection of the surface with the plane y = h.
std::vector<Segment> slice(const Mesh& m, double h) {
  std::vector<Segment> out;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    Eigen::Vector2d pts[2];
    int n = 0;
    for (int k = 0; k < 3 && n < 2; ++k) {
      const Eigen::Vector3d p = m.V.row(m.F(f, k)), q = m.V.row(m.F(f, (k + 1) % 3));
      const double dp = p.y() - h, dq = q.y() - h;
      if ((dp < 0) == (dq < 0)) continue;  // no crossing (a vertex exactly on the plane counts as above)
      const double t = dp / (dp - dq);
      const Eigen::Vector3d x = p + t * (q - p);
      pts[n++] = {x.x(), x.z()};
    }
    if (n == 2) out.push_back({pts[0], pts[1]});
  }
  return out;
}

double perimeter(const std::vector<Segment>& s) {
  double p = 0.0;
  for (const auto& seg : s) p += (seg.b - seg.a).norm();
  return p;
}

// Length of the chord through c along u: farthest crossings on each side.
double chord(const std::vector<Segment>& s, const Eigen::Vector2d& c, const Eigen::Vector2d& u) {
  const Eigen::Vector2d nrm(-u.y(), u.x());
  double plus = 0.0, minus = 0.0;
  for (const auto& seg : s) {
    const double da = (seg.a - c).dot(nrm), db = (seg.b - c).dot(nrm);
    if ((da < 0) == (db < 0)) continue;
    const double t = da / (da - db);
    const double along = (seg.a + t * (seg.b - seg.a) - c).dot(u);
    plus = std::max(plus, along);
    minus = std::min(minus, along);
  }
  return plus - minus;
}

// Boundary edges (used by one face) as vertex pairs.
std::vector<std::pair<int, int>> boundary_edges(const Mesh& m) {
  std::vector<long long> edges;
  edges.reserve(static_cast<std::size_t>(3 * m.F.rows()));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const long long i = m.F(f, k), j = m.F(f, (k + 1) % 3);
      edges.push_back(std::min(i, j) << 32 | std::max(i, j));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::pair<int, int>> out;
  for (std::size_t e = 0; e < edges.size();) {
    std::size_t g = e;
    while (g < edges.size() && edges[g] == edges[e]) ++g;
    if (g - e == 1) out.emplace_back(static_cast<int>(edges[e] >> 32), static_cast<int>(edges[e] & 0xFFFFFFFF));
    e = g;
  }
  return out;
}

// A section curve ends only where the plane cuts an open rim: the section
// at y = h is closed when no boundary edge crosses it.
bool section_closed(const Mesh& m, const std::vector<std::pair<int, int>>& rim, double h) {
  for (const auto& [i, j] : rim)
    if ((m.V(i, 1) - h < 0) != (m.V(j, 1) - h < 0)) return false;
  return true;
}

// The closed section of largest perimeter in the middle of the vault (below
// it the face and neck, above it sections shrink anyway); NaN when every
// plane there cuts an open rim.
double measurement_plane(const Mesh& head, const std::vector<std::pair<int, int>>& rim, const IndexOptions& o) {
  const double y0 = head.V.col(1).minCoeff(), y1 = head.V.col(1).maxCoeff();
  double best = -1.0, plane = std::numeric_limits<double>::quiet_NaN();
  for (double h = y0 + o.plane_band_bottom * (y1 - y0); h <= y1 - o.plane_band_top * (y1 - y0); h += o.plane_step_mm) {
    if (!section_closed(head, rim, h)) continue;
    const double p = perimeter(slice(head, h));
    if (p > best) {
      best = p;
      plane = h;
    }
  }
  return plane;
}

// Volume above the plane: divergence theorem with the apex on the plane,
// so the (implicit) planar cap contributes nothing; triangles crossing the
// plane are clipped. mL.
double volume_above(const Mesh& head, double h, const Eigen::Vector2d& c) {
  const Eigen::Vector3d apex(c.x(), h, c.y());
  double six_v = 0.0;
  for (Eigen::Index f = 0; f < head.F.rows(); ++f) {
    std::vector<Eigen::Vector3d> poly;  // the part of the triangle above the plane
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = head.V.row(head.F(f, k)), q = head.V.row(head.F(f, (k + 1) % 3));
      const double dp = p.y() - h, dq = q.y() - h;
      if (dp >= 0) poly.push_back(p);
      if ((dp < 0) != (dq < 0)) poly.push_back(p + dp / (dp - dq) * (q - p));
    }
    for (std::size_t k = 2; k < poly.size(); ++k)
      six_v += (poly[0] - apex).dot((poly[k - 1] - apex).cross(poly[k] - apex));
  }
  return std::abs(six_v) / 6.0 / 1000.0;
}

}  // namespace

HeadIndices head_indices(const Mesh& scan, const IndexOptions& o) {
  if (scan.F.rows() == 0) throw InputError("mesh has no faces", {{}, {}, "head indices"});
  HeadIndices r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.cephalic_index = r.cvai = r.diagonal_left_mm = r.diagonal_right_mm = nan;
  r.head_circumference_mm = r.volume_ml = r.width_mm = r.length_mm = r.plane_height_mm = nan;
  // Small holes (hair, scanner gaps) are closed first; the open base of a
  // scan stays open.
  HoleFillingReport filled;
  const Mesh head = fill_holes(scan, o.fill_holes, &filled);
  r.holes_filled = filled.holes_filled;
  r.filled_area_mm2 = filled.filled_area_mm2;
  const std::vector<std::pair<int, int>> rim = boundary_edges(head);
  r.plane_height_mm = measurement_plane(head, rim, o);
  const std::vector<Segment> section =
      std::isnan(r.plane_height_mm) ? std::vector<Segment>{} : slice(head, r.plane_height_mm);
  if (section.size() < 8) {
    const std::string why =
        "no closed axial cross-section through the middle of the vault: the scan is partial "
        "(open across every plane there)";
    for (const char* k : {"cephalic_index", "cvai", "head_circumference_mm", "volume_ml"}) r.unavailable[k] = why;
    return r;
  }
  r.head_circumference_mm = perimeter(section);

  // Width and length over the surface above the plane.
  double xmin = 1e300, xmax = -1e300, zmin = 1e300, zmax = -1e300;
  for (Eigen::Index v = 0; v < head.V.rows(); ++v)
    if (head.V(v, 1) >= r.plane_height_mm) {
      xmin = std::min(xmin, head.V(v, 0));
      xmax = std::max(xmax, head.V(v, 0));
      zmin = std::min(zmin, head.V(v, 2));
      zmax = std::max(zmax, head.V(v, 2));
    }
  r.width_mm = xmax - xmin;
  r.length_mm = zmax - zmin;
  r.cephalic_index = 100.0 * r.width_mm / r.length_mm;

  // CVAI diagonals through the centre of the section's bounding box.
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& sg : section) {
    lo = lo.cwiseMin(sg.a);
    hi = hi.cwiseMax(sg.a);
  }
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  const double a = o.diagonal_angle_deg * std::numbers::pi / 180.0;
  // (x, z): the left-anterior diagonal leans towards +x from the +z axis.
  r.diagonal_left_mm = chord(section, c, Eigen::Vector2d(std::sin(a), std::cos(a)));
  r.diagonal_right_mm = chord(section, c, Eigen::Vector2d(-std::sin(a), std::cos(a)));
  r.cvai =
      100.0 * std::abs(r.diagonal_left_mm - r.diagonal_right_mm) / std::max(r.diagonal_left_mm, r.diagonal_right_mm);

  // The volume needs a closed vault: an open rim above the plane (a hole
  // longer than the filled ones) would make it meaningless.
  long long open_above = 0;
  for (const auto& [i, j] : rim)
    if (head.V(i, 1) > r.plane_height_mm + o.open_rim_margin_mm &&
        head.V(j, 1) > r.plane_height_mm + o.open_rim_margin_mm)
      ++open_above;
  if (open_above > 0) {
    char why[200];
    std::snprintf(why, sizeof why,
                  "the vault is open above the measurement plane (%lld boundary edges there, in holes longer than "
                  "%.0f mm round)",
                  open_above, o.fill_holes.max_perimeter_mm);
    r.unavailable["volume_ml"] = why;
  } else {
    r.volume_ml = volume_above(head, r.plane_height_mm, c);
  }
  return r;
}

}  // namespace cranio
