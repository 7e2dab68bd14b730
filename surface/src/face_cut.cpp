// Face cut below the brow, placed in the head's own axes (surface.h,
// docs/atlas.md "Face cut"). Mesh frame roughly LPS, mm.
#include <cranio/core/error.h>
#include <cranio/core/mesh_info.h>
#include <cranio/surface.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace cranio {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The head's axes: lateral is the profile plane's normal; superior and
// posterior span the plane.
struct Axes {
  Eigen::Vector3d origin, lateral, superior, posterior;
};

// A point of the mid-sagittal profile: height along superior and depth
// along anterior (-posterior), both from the origin.
struct ProfilePoint {
  double h = 0.0, anterior = 0.0;
  Eigen::Vector3d point;
};

// The front and back outlines of the profile, each top down, one point per
// bin of height (the most anterior crossing in front, the most posterior
// behind; empty bins skipped).
struct Profiles {
  std::vector<ProfilePoint> front, back;
  std::vector<ProfilePoint> crossings;  // every edge crossing of the plane
  double mid = 0.0;                     // anterior half-way between the extremes: front from here on
  double top = 0.0, height = 0.0;       // extent of the mesh along superior
};

Axes initial_axes(const Mesh& m, const std::optional<SagittalPlane>& plane) {
  Axes a;
  if (plane) {
    a.origin = plane->point;
    a.lateral = plane->normal.normalized();
  } else {
    a.origin = 0.5 * (m.V.colwise().minCoeff() + m.V.colwise().maxCoeff()).transpose();
    a.lateral = Eigen::Vector3d::UnitX();
  }
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  a.superior = (z - z.dot(a.lateral) * a.lateral).normalized();
  a.posterior = a.superior.cross(a.lateral);  // z x x = y in LPS
  return a;
}

// Where the mesh's edges cross the plane, as profile points.
std::vector<ProfilePoint> plane_crossings(const Mesh& m, const Axes& ax) {
  std::vector<ProfilePoint> out;
  const Eigen::VectorXd d = (m.V.rowwise() - ax.origin.transpose()) * ax.lateral;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      // Each edge in the same order from both its faces: the two crossings
      // are then the same point exactly (the hull below needs that).
      const int i = std::min(m.F(f, k), m.F(f, (k + 1) % 3)), j = std::max(m.F(f, k), m.F(f, (k + 1) % 3));
      const double da = d(i), db = d(j);
      if (!(da * db < 0.0) && da != 0.0) continue;
      const Eigen::Vector3d a = m.V.row(i).transpose(), b = m.V.row(j).transpose();
      const Eigen::Vector3d p = da == db ? a : Eigen::Vector3d(a + (b - a) * (da / (da - db)));
      const Eigen::Vector3d r = p - ax.origin;
      out.push_back({r.dot(ax.superior), -r.dot(ax.posterior), p});
    }
  return out;
}

Profiles midline_profiles(const Mesh& m, const Axes& ax, double bin_mm) {
  Profiles out;
  const Eigen::VectorXd h = (m.V.rowwise() - ax.origin.transpose()) * ax.superior;
  out.top = h.maxCoeff();
  out.height = out.top - h.minCoeff();
  out.crossings = plane_crossings(m, ax);
  const std::vector<ProfilePoint>& cross = out.crossings;
  if (cross.empty()) return out;
  const auto [lo, hi] = std::minmax_element(
      cross.begin(), cross.end(), [](const ProfilePoint& a, const ProfilePoint& b) { return a.anterior < b.anterior; });
  const double mid = out.mid = 0.5 * (lo->anterior + hi->anterior);
  const auto bins = static_cast<std::size_t>(std::ceil(out.height / bin_mm)) + 1;
  std::vector<std::optional<ProfilePoint>> front(bins), back(bins);
  for (const ProfilePoint& p : cross) {
    const auto bin = std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, (out.top - p.h) / bin_mm)));
    if (p.anterior >= mid) {
      if (!front[bin] || p.anterior > front[bin]->anterior) front[bin] = p;
    } else if (!back[bin] || p.anterior < back[bin]->anterior) {
      back[bin] = p;
    }
  }
  for (std::size_t b = 0; b < bins; ++b) {
    if (front[b]) out.front.push_back(*front[b]);
    if (back[b]) out.back.push_back(*back[b]);
  }
  return out;
}

// Glabella (the forehead's most anterior point before the dip) and nasion
// (the deepest point before the rise) on the front outline.
struct BrowSearch {
  FaceCutStatus status = FaceCutStatus::NoFace;
  std::size_t glabella = 0, nasion = 0;
};

// Whether the outline, from index `from` on, reaches a tip and then falls
// back by at least `fall_mm` (a nose, not the end of the scan).
bool protrudes(const std::vector<ProfilePoint>& prof, std::size_t from, double fall_mm) {
  double tip = prof[from].anterior;
  for (std::size_t k = from; k < prof.size(); ++k) {
    tip = std::max(tip, prof[k].anterior);
    if (tip - prof[k].anterior >= fall_mm) return true;
  }
  return false;
}

BrowSearch find_brow(const Profiles& p, const FaceCutOptions& o) {
  const std::vector<ProfilePoint>& prof = p.front;
  BrowSearch out;
  std::size_t glabella = 0;
  for (std::size_t i = 0; i < prof.size(); ++i) {
    if (prof[i].anterior > prof[glabella].anterior) glabella = i;
    if (prof[glabella].anterior - prof[i].anterior < o.dip_mm) continue;
    std::size_t nasion = i;
    for (std::size_t j = i; j < prof.size(); ++j) {
      if (prof[j].anterior < prof[nasion].anterior) nasion = j;
      if (prof[j].anterior - prof[nasion].anterior < o.rise_mm) continue;
      // A dip and a rise: a face, if the brow is in the top of the head. A
      // deep one is a face without its brow only if the rise falls away
      // again like a nose; otherwise it is the edge of a cut base.
      const bool deep = p.top - prof[glabella].h > o.max_glabella_depth_fraction * p.height;
      out.status = !deep                           ? FaceCutStatus::Cut
                   : protrudes(prof, j, o.rise_mm) ? FaceCutStatus::NoBrow
                                                   : FaceCutStatus::NoFace;
      out.glabella = glabella;
      out.nasion = nasion;
      return out;
    }
    return out;  // the profile falls away and never rises: no nose
  }
  return out;
}

// The bridge across the brow's dip and the nasion behind it, from the
// profile's shape alone. Among the front crossings within bridge_radius_mm
// of the dip, the anterior edge of their convex hull over the dip (the dip
// projects into it, behind it), and the crossing deepest behind that edge
// (seen along the edge in 1 mm strips, so that crossings inside the head do
// not count) is the nasion. Found again around that nasion until it stays:
// the crossings then depend on the head, not on where the scan put the dip.
struct Bridge {
  Eigen::Vector3d top, bottom;
  ProfilePoint nasion;
  double depth_mm = 0.0;
};

double cross2(const ProfilePoint& o, const ProfilePoint& a, const ProfilePoint& b) {
  return (a.h - o.h) * (b.anterior - o.anterior) - (a.anterior - o.anterior) * (b.h - o.h);
}

// The deepest outline point behind the edge bottom -> top.
Bridge pocket(const std::vector<ProfilePoint>& pts, const ProfilePoint& bottom, const ProfilePoint& top) {
  Bridge b{top.point, bottom.point, bottom, 0.0};
  const double length = (top.point - bottom.point).norm();
  if (!(length > 0.0)) return b;
  const Eigen::Vector3d u = (top.point - bottom.point) / length;
  std::vector<std::optional<std::pair<double, ProfilePoint>>> strip(static_cast<std::size_t>(length) + 1);
  for (const ProfilePoint& q : pts) {
    const Eigen::Vector3d r = q.point - bottom.point;
    const double t = r.dot(u);
    if (t < 0.0 || t > length) continue;
    const double depth = (r - t * u).norm();
    auto& s = strip[std::min(strip.size() - 1, static_cast<std::size_t>(t))];
    if (!s || depth < s->first) s = std::make_pair(depth, q);
  }
  for (const auto& s : strip)
    if (s && s->first > b.depth_mm) {
      b.depth_mm = s->first;
      b.nasion = s->second;
    }
  return b;
}

std::optional<Bridge> bridge_around(const Profiles& prof, const ProfilePoint& dip, double radius) {
  std::vector<ProfilePoint> pts;
  for (const ProfilePoint& q : prof.crossings)
    if (q.anterior >= prof.mid && (q.point - dip.point).norm() <= radius) pts.push_back(q);
  std::sort(pts.begin(), pts.end(), [](const ProfilePoint& a, const ProfilePoint& b) { return a.h < b.h; });
  std::vector<ProfilePoint> hull;  // the anterior chain, by height
  for (const ProfilePoint& q : pts) {
    while (hull.size() >= 2 && cross2(hull[hull.size() - 2], hull.back(), q) >= 0.0) hull.pop_back();
    hull.push_back(q);
  }
  // The chain runs up the face by height: the edge over the dip is the one
  // whose ends' heights bracket the dip's. (The edge the dip lies farthest
  // behind, by perpendicular projection, was on a real MRI head the nose's
  // near-horizontal underside, 44 mm from the nasion: the head's vertical
  // then came out 70 degrees off.)
  std::optional<std::size_t> over;
  for (std::size_t i = 0; i + 1 < hull.size() && !over; ++i)
    if (hull[i].h <= dip.h && dip.h <= hull[i + 1].h && hull[i + 1].h > hull[i].h &&
        cross2(hull[i], hull[i + 1], dip) <= 0.0)
      over = i;
  if (!over) return std::nullopt;
  const Bridge b = pocket(pts, hull[*over], hull[*over + 1]);
  if (!(b.depth_mm > 0.0)) return std::nullopt;
  return b;
}

std::optional<Bridge> find_bridge(const Profiles& prof, ProfilePoint dip, double radius) {
  constexpr int kRounds = 6;
  std::optional<Bridge> b;
  for (int round = 0; round < kRounds; ++round) {
    b = bridge_around(prof, dip, radius);
    if (!b || (b->nasion.point - dip.point).norm() < 1e-9) return b;
    dip = b->nasion;
  }
  return b;
}

// The head's vertical: the bridge's direction (nose to forehead) turned
// forwards about the lateral axis.
Axes axes_from_bridge(const Axes& ax, const Bridge& b, double angle_deg) {
  Axes out = ax;
  const Eigen::Vector3d up = (b.top - b.bottom).normalized();
  Eigen::Vector3d forward = ax.lateral.cross(up);
  if (forward.dot(ax.posterior) > 0.0) forward = -forward;
  out.superior = (std::cos(angle_deg * kDeg) * up + std::sin(angle_deg * kDeg) * forward).normalized();
  out.posterior = out.superior.cross(out.lateral);  // z x x = y in LPS
  return out;
}

void validate(const FaceCutOptions& o) {
  if (!(o.bin_mm > 0) || !(o.dip_mm > 0) || !(o.rise_mm > 0) || !(std::abs(o.tilt_deg) < 80.0) ||
      !(o.max_glabella_depth_fraction > 0) || !(o.bridge_radius_mm > 0) || !(std::abs(o.bridge_angle_deg) < 80.0))
    throw InputError("invalid face cut options", {{}, {}, "[face_cut]"},
                     "bin_mm, dip_mm, rise_mm, max_glabella_depth_fraction and bridge_radius_mm must be positive, "
                     "|tilt_deg| and |bridge_angle_deg| below 80");
}

std::string no_cut_reason(FaceCutStatus s, double fraction) {
  if (s == FaceCutStatus::NoFace) return "the mid-sagittal profile has no nose below a brow: no face";
  return "the mid-sagittal profile rises like a nose, but no brow was found in the top " +
         std::to_string(static_cast<int>(std::lround(100.0 * fraction))) + " % of the head's height";
}

}  // namespace

FaceCut face_cut(const Mesh& head, const FaceCutOptions& o, const std::optional<SagittalPlane>& mid_plane) {
  validate(o);
  FaceCut out;
  out.mesh = head;
  if (head.V.rows() == 0 || head.F.rows() == 0) {
    out.reason = "the surface has no faces";
    return out;
  }
  out.in_given_plane = mid_plane.has_value();
  const Axes start = initial_axes(head, mid_plane);
  const Profiles prof = midline_profiles(head, start, o.bin_mm);
  const BrowSearch brow = find_brow(prof, o);
  out.status = brow.status;
  const auto bridge =
      brow.status == FaceCutStatus::Cut ? find_bridge(prof, prof.front[brow.nasion], o.bridge_radius_mm) : std::nullopt;
  if (!bridge) {
    if (brow.status == FaceCutStatus::Cut) out.status = FaceCutStatus::NoBrow;
    out.reason = no_cut_reason(out.status, o.max_glabella_depth_fraction);
    return out;
  }
  const Axes ax = axes_from_bridge(start, *bridge, o.bridge_angle_deg);
  out.glabella = prof.front[brow.glabella].point;
  out.bridge_top = bridge->top;
  out.bridge_bottom = bridge->bottom;
  out.nasion = bridge->nasion.point;
  out.nasion_depth_mm = bridge->depth_mm;
  out.face_found = true;
  out.superior = ax.superior;
  out.posterior = ax.posterior;
  // Kept: above a plane through the nasion descending towards posterior.
  const double t = o.tilt_deg * kDeg;
  out.plane_point = out.nasion + o.offset_mm * ax.superior;
  out.plane_normal = std::cos(t) * ax.superior + std::sin(t) * ax.posterior;
  Mesh cut = crop_by_plane(head, out.plane_point, out.plane_normal);
  out.mesh = cleanup_mesh(cut, o.cleanup);
  out.mesh.frame = head.frame;
  out.removed_area_mm2 = surface_area(head) - surface_area(out.mesh);
  return out;
}

}  // namespace cranio
