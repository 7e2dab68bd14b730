// Mesh cleanup through CGAL's polygon mesh processing (the only CGAL
// translation unit of the surface stage): soup repair, orientation with
// non-manifold vertices split, degenerate faces, small components and
// isolated vertices.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <algorithm>
#include <array>
#include <numeric>
#include <optional>
#include <vector>

#include "mesh_topology.h"

namespace cranio {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

// Faces whose squared area is within this share of |e1|^2 |e2|^2 may be
// exactly degenerate: CGAL's exact predicates decide them.
constexpr double kNearZeroArea2 = 1e-20;

// The faces to keep: the largest component, or those of at least
// min_component_fraction of the faces (CGAL's rules, counted in faces).
std::vector<char> kept_components(const std::vector<std::array<int, 3>>& nb, const std::vector<char>& usable,
                                  const CleanupOptions& options, CleanupReport& r) {
  int count = 0;
  const std::vector<int> label = surface_detail::face_components(nb, usable, count);
  std::vector<long long> size(static_cast<std::size_t>(count), 0);
  for (int l : label)
    if (l >= 0) ++size[static_cast<std::size_t>(l)];
  const long long total = std::accumulate(size.begin(), size.end(), 0LL);
  std::vector<char> keep_label(size.size(), 1);
  if (options.keep_largest_component && count > 0) {
    const auto largest = std::max_element(size.begin(), size.end()) - size.begin();
    std::fill(keep_label.begin(), keep_label.end(), 0);
    keep_label[static_cast<std::size_t>(largest)] = 1;
  } else if (!options.keep_largest_component && options.min_component_fraction > 0.0) {
    const auto threshold = static_cast<long long>(options.min_component_fraction * static_cast<double>(total));
    for (std::size_t l = 0; l < size.size(); ++l) keep_label[l] = size[l] >= threshold ? 1 : 0;
  }
  std::vector<char> keep(label.size(), 0);
  for (std::size_t f = 0; f < label.size(); ++f)
    keep[f] = label[f] >= 0 && keep_label[static_cast<std::size_t>(label[f])];
  for (std::size_t l = 0; l < size.size(); ++l)
    if (!keep_label[l]) {
      ++r.components_removed;
      r.component_faces_removed += size[l];
    }
  return keep;
}

// A mesh that is already a clean oriented manifold (iso-surfaces of a mask
// usually are) needs only the component rule and the isolated vertices:
// done here in O(F log F), CGAL's soup repair being ~10x slower. Empty when
// the mesh needs the repair; throws on face indices out of range.
std::optional<Mesh> cleanup_clean_manifold(const Mesh& mesh, const CleanupOptions& options, CleanupReport& r) {
  std::vector<char> usable(static_cast<std::size_t>(mesh.F.rows()), 1);
  long long repeated = 0;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    if (a < 0 || b < 0 || c < 0 || a >= mesh.V.rows() || b >= mesh.V.rows() || c >= mesh.V.rows())
      throw InputError("face index out of range", ErrorContext("", "", "face " + std::to_string(f)));
    if (a == b || b == c || a == c) {
      usable[static_cast<std::size_t>(f)] = 0;
      ++repeated;
    }
  }
  std::vector<std::array<int, 3>> nb;
  if (repeated > 0 && !options.remove_degenerate_faces) return std::nullopt;
  if (!surface_detail::is_clean_manifold(mesh.V, mesh.F, usable, nb, kNearZeroArea2)) return std::nullopt;
  r.degenerate_faces_removed = repeated;
  Mesh out = surface_detail::submesh(mesh, kept_components(nb, usable, options, r));
  std::vector<char> used(static_cast<std::size_t>(mesh.V.rows()), 0);
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    if (usable[static_cast<std::size_t>(f)])
      for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(mesh.F(f, k))] = 1;
  r.isolated_vertices_removed = std::count(used.begin(), used.end(), 0);
  r.repaired = false;
  return out;
}

}  // namespace

Mesh cleanup_mesh(const Mesh& mesh, const CleanupOptions& options, CleanupReport* report) {
  if (!(options.min_component_fraction >= 0.0 && options.min_component_fraction <= 1.0))
    throw ConfigError("min_component_fraction must be in [0, 1]", {{}, {}, "cleanup min_component_fraction"});
  CleanupReport r;
  if (std::optional<Mesh> out = cleanup_clean_manifold(mesh, options, r)) {
    if (report != nullptr) *report = r;
    return std::move(*out);
  }
  std::vector<Point> points(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    points[static_cast<std::size_t>(i)] = Point(mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(static_cast<std::size_t>(mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const int a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
    // Repeated vertices: counted and dropped here, before the soup repair.
    if (options.remove_degenerate_faces && (a == b || b == c || a == c)) {
      ++r.degenerate_faces_removed;
      continue;
    }
    polygons.push_back({static_cast<std::size_t>(a), static_cast<std::size_t>(b), static_cast<std::size_t>(c)});
  }
  const std::size_t faces_in = polygons.size();
  if (options.remove_degenerate_faces) {
    // Merges duplicate points and drops polygons with repeated vertices or duplicates.
    PMP::repair_polygon_soup(points, polygons);
  }
  std::size_t points_before = points.size();
  if (options.repair_non_manifold) {
    PMP::orient_polygon_soup(points, polygons);
    r.non_manifold_vertices_split = static_cast<long long>(points.size() - points_before);
  }
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  r.non_manifold_faces_removed = static_cast<long long>(polygons.size()) - static_cast<long long>(sm.number_of_faces());
  if (options.remove_degenerate_faces) {
    const std::size_t before = sm.number_of_faces();
    PMP::remove_degenerate_faces(sm);
    sm.collect_garbage();
    r.degenerate_faces_removed += static_cast<long long>(faces_in - polygons.size() + before - sm.number_of_faces());
  }
  {
    const std::size_t before = sm.number_of_faces();
    std::size_t removed = 0;
    if (options.keep_largest_component) {
      removed = PMP::keep_largest_connected_components(sm, 1);
    } else if (options.min_component_fraction > 0.0) {
      const auto threshold = static_cast<std::size_t>(options.min_component_fraction * static_cast<double>(before));
      removed = PMP::keep_large_connected_components(sm, threshold);
    }
    sm.collect_garbage();
    r.components_removed = static_cast<long long>(removed);
    r.component_faces_removed = static_cast<long long>(before - sm.number_of_faces());
  }
  {
    const std::size_t before = sm.number_of_vertices();
    PMP::remove_isolated_vertices(sm);
    sm.collect_garbage();
    r.isolated_vertices_removed = static_cast<long long>(before - sm.number_of_vertices());
  }
  Mesh out;
  out.frame = mesh.frame;
  out.V.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.V.row(static_cast<Eigen::Index>(v.idx())) = Eigen::RowVector3d(p.x(), p.y(), p.z());
  }
  out.F.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  for (auto f : sm.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      if (k < 3) out.F(static_cast<Eigen::Index>(f.idx()), k) = static_cast<int>(v.idx());
      ++k;
    }
  }
  // Cleanup merges, splits and drops vertices but never moves one.
  if (mesh.has_colors() || !mesh.arrays.empty()) carry_vertex_attributes(mesh, out);
  if (report != nullptr) *report = r;
  return out;
}

}  // namespace cranio
