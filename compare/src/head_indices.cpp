// Cephalic index, CVAI, head circumference and cranial volume from an axial
// cross-section of the head surface (head frame: x left, y superior,
// z anterior).
#include <cranio/compare.h>
#include <cranio/core/error.h>

#include <algorithm>
#include <cmath>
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

}  // namespace

HeadIndices head_indices(const Mesh& head, const IndexOptions& o) {
  if (head.F.rows() == 0) throw InputError("mesh has no faces", {{}, {}, "head indices"});
  const double y0 = head.V.col(1).minCoeff(), y1 = head.V.col(1).maxCoeff();
  // Search the middle of the vault: below it the face and neck, above it
  // sections shrink anyway.
  HeadIndices r;
  double best = -1.0;
  for (double h = y0 + 0.3 * (y1 - y0); h <= y1 - 0.2 * (y1 - y0); h += o.plane_step_mm) {
    const double p = perimeter(slice(head, h));
    if (p > best) {
      best = p;
      r.plane_height_mm = h;
    }
  }
  const std::vector<Segment> section = slice(head, r.plane_height_mm);
  if (section.size() < 8)
    throw InputError("no closed cross-section found on the measurement plane", {{}, {}, "head indices"},
                     "check that the mesh is a head in the head frame (y superior)");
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
  for (const auto& s : section) {
    lo = lo.cwiseMin(s.a);
    hi = hi.cwiseMax(s.a);
  }
  const Eigen::Vector2d c = 0.5 * (lo + hi);
  const double a = o.diagonal_angle_deg * std::numbers::pi / 180.0;
  // (x, z): the left-anterior diagonal leans towards +x from the +z axis.
  r.diagonal_left_mm = chord(section, c, Eigen::Vector2d(std::sin(a), std::cos(a)));
  r.diagonal_right_mm = chord(section, c, Eigen::Vector2d(-std::sin(a), std::cos(a)));
  r.cvai =
      100.0 * std::abs(r.diagonal_left_mm - r.diagonal_right_mm) / std::max(r.diagonal_left_mm, r.diagonal_right_mm);

  // The volume needs a closed vault: boundary edges above the plane (holes
  // in the scan's cranium) would make it meaningless.
  {
    std::vector<std::pair<long long, int>> edges;
    edges.reserve(static_cast<std::size_t>(3 * head.F.rows()));
    for (Eigen::Index f = 0; f < head.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const long long i = head.F(f, k), j = head.F(f, (k + 1) % 3);
        edges.emplace_back(std::min(i, j) << 32 | std::max(i, j), 0);
      }
    std::sort(edges.begin(), edges.end());
    long long open_above = 0;
    for (std::size_t e = 0; e < edges.size();) {
      std::size_t g = e;
      while (g < edges.size() && edges[g].first == edges[e].first) ++g;
      if (g - e == 1) {
        const auto i = static_cast<Eigen::Index>(edges[e].first >> 32),
                   j = static_cast<Eigen::Index>(edges[e].first & 0xFFFFFFFF);
        if (head.V(i, 1) > r.plane_height_mm + 1.0 && head.V(j, 1) > r.plane_height_mm + 1.0) ++open_above;
      }
      e = g;
    }
    if (open_above > 0)
      throw InputError("the surface is open above the measurement plane (" + std::to_string(open_above) +
                           " boundary edges there); the cranial volume and circumference need a closed vault",
                       ErrorContext("", "", "surface"),
                       "fill the holes in the scan (for example in MeshLab), or re-export it without gaps");
  }

  // Volume above the plane: divergence theorem with the apex on the plane,
  // so the (implicit) planar cap contributes nothing; triangles crossing the
  // plane are clipped.
  const Eigen::Vector3d apex(c.x(), r.plane_height_mm, c.y());
  double six_v = 0.0;
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& w) {
    six_v += (p - apex).dot((q - apex).cross(w - apex));
  };
  for (Eigen::Index f = 0; f < head.F.rows(); ++f) {
    std::vector<Eigen::Vector3d> poly;  // the part of the triangle above the plane
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = head.V.row(head.F(f, k)), q = head.V.row(head.F(f, (k + 1) % 3));
      const double dp = p.y() - r.plane_height_mm, dq = q.y() - r.plane_height_mm;
      if (dp >= 0) poly.push_back(p);
      if ((dp < 0) != (dq < 0)) poly.push_back(p + dp / (dp - dq) * (q - p));
    }
    for (std::size_t k = 2; k < poly.size(); ++k) add(poly[0], poly[k - 1], poly[k]);
  }
  r.volume_ml = std::abs(six_v) / 6.0 / 1000.0;
  return r;
}

}  // namespace cranio
