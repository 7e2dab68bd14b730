// Face cut below the brow, found on the mid-sagittal profile (surface.h).
// LPS mm: anterior is -y, up is +z.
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

// The front half of the mid-sagittal profile: where the mesh's edges cross
// the plane x = centre, the most anterior crossing in each z bin, top down
// (empty bins skipped).
struct ProfilePoint {
  double z, anterior;  // anterior = -y
  Eigen::Vector3d point;
};

std::vector<ProfilePoint> midline_profile(const Mesh& m, const FaceCutOptions& o) {
  const double x_mid = 0.5 * (m.V.col(0).minCoeff() + m.V.col(0).maxCoeff());
  const double y_mid = 0.5 * (m.V.col(1).minCoeff() + m.V.col(1).maxCoeff());
  const double top = m.V.col(2).maxCoeff(), bottom = m.V.col(2).minCoeff();
  const auto bins = static_cast<std::size_t>(std::ceil((top - bottom) / o.bin_mm)) + 1;
  std::vector<std::optional<ProfilePoint>> best(bins);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = m.V.row(m.F(f, k)).transpose(), b = m.V.row(m.F(f, (k + 1) % 3)).transpose();
      const double da = a.x() - x_mid, db = b.x() - x_mid;
      if (!(da * db < 0.0) && da != 0.0) continue;
      const Eigen::Vector3d p = da == db ? a : Eigen::Vector3d(a + (b - a) * (da / (da - db)));
      if (p.y() > y_mid) continue;  // the back of the head
      const auto bin = std::min(bins - 1, static_cast<std::size_t>((top - p.z()) / o.bin_mm));
      if (!best[bin] || -p.y() > best[bin]->anterior) best[bin] = ProfilePoint{p.z(), -p.y(), p};
    }
  std::vector<ProfilePoint> out;
  for (const auto& p : best)
    if (p) out.push_back(*p);
  return out;
}

// Glabella (index of the forehead's most anterior point before the dip)
// and nasion (deepest point before the rise), or nothing.
std::optional<std::pair<std::size_t, std::size_t>> find_nasion(const std::vector<ProfilePoint>& prof, double top,
                                                               double height, const FaceCutOptions& o) {
  std::size_t glabella = 0;
  for (std::size_t i = 0; i < prof.size(); ++i) {
    if (prof[i].anterior > prof[glabella].anterior) glabella = i;
    if (prof[glabella].anterior - prof[i].anterior < o.dip_mm) continue;
    if (top - prof[glabella].z > o.max_glabella_depth_fraction * height) return std::nullopt;
    std::size_t nasion = i;
    for (std::size_t j = i; j < prof.size(); ++j) {
      if (prof[j].anterior < prof[nasion].anterior) nasion = j;
      if (prof[j].anterior - prof[nasion].anterior >= o.rise_mm) return std::make_pair(glabella, nasion);
    }
    return std::nullopt;  // the profile falls away and never rises: no nose
  }
  return std::nullopt;
}

}  // namespace

FaceCut face_cut(const Mesh& head, const FaceCutOptions& o) {
  if (!(o.bin_mm > 0) || !(o.dip_mm > 0) || !(o.rise_mm > 0) || !(std::abs(o.tilt_deg) < 80.0) ||
      !(o.max_glabella_depth_fraction > 0))
    throw InputError("invalid face cut options", {{}, {}, "[face_cut]"},
                     "bin_mm, dip_mm, rise_mm and max_glabella_depth_fraction must be positive, "
                     "|tilt_deg| below 80");
  FaceCut out;
  out.mesh = head;
  if (head.V.rows() == 0 || head.F.rows() == 0) return out;
  const double top = head.V.col(2).maxCoeff(), height = top - head.V.col(2).minCoeff();
  const std::vector<ProfilePoint> prof = midline_profile(head, o);
  const auto found = find_nasion(prof, top, height, o);
  if (!found) return out;
  out.face_found = true;
  out.glabella = prof[found->first].point;
  out.nasion = prof[found->second].point;
  // Kept: z - z0 >= -tan(tilt) (y - y0), i.e. above a plane descending
  // towards +y (posterior).
  const double t = o.tilt_deg * std::numbers::pi / 180.0;
  out.plane_point = out.nasion + Eigen::Vector3d(0.0, 0.0, o.offset_mm);
  out.plane_normal = Eigen::Vector3d(0.0, std::sin(t), std::cos(t));
  Mesh cut = crop_by_plane(head, out.plane_point, out.plane_normal);
  CleanupOptions keep_vault;  // pieces the plane cut off from the vault (an ear lobe, the chin's tip)
  keep_vault.keep_largest_component = true;
  out.mesh = cleanup_mesh(cut, keep_vault);
  out.mesh.frame = head.frame;
  out.removed_area_mm2 = surface_area(head) - surface_area(out.mesh);
  return out;
}

}  // namespace cranio
