// Outer-shell selection by ambient occlusion (thesis 4.2.2, MeshLab's step):
// each face looks along K well-distributed directions of its front
// hemisphere; its visibility is the share of rays that escape the mesh.
// Inner layers (closed sinuses, the depths of airways and ear canals,
// doubled shells) see almost nothing. Ray casting is Embree 3's.
#include <cranio/core/error.h>
#include <cranio/core/kd_tree.h>
#include <cranio/surface.h>
#include <embree3/rtcore.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mesh_topology.h"

namespace cranio {
namespace {

// Spherical Fibonacci points: near-uniform directions for any K.
std::vector<Eigen::Vector3f> fibonacci_directions(int k) {
  std::vector<Eigen::Vector3f> dirs;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < k; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / k;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * i;
    dirs.emplace_back(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                      static_cast<float>(z));
  }
  return dirs;
}

// RAII for the Embree handles.
struct Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

// Rays start this many face sizes off the face, and ignore hits closer than
// that: no self-hit on its own plane or its neighbours' in float.
constexpr float kRayOffset = 1e-3f;

// Whether each face sees the outside along at least min_visibility of its
// front-hemisphere directions; `rays` receives the number cast. A face's
// rays stop as soon as the answer is known (about half of them on the skin
// and in closed inner layers alike).
std::vector<char> face_visible(const Mesh& mesh, int directions, double min_visibility, long long& rays) {
  const auto nf = static_cast<std::size_t>(mesh.F.rows());
  Embree e;
  e.device = rtcNewDevice(nullptr);
  if (!e.device) throw ComputationError("cannot start Embree");
  e.scene = rtcNewScene(e.device);
  rtcSetSceneFlags(e.scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geom = rtcNewGeometry(e.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), static_cast<std::size_t>(mesh.V.rows())));
  auto* ib = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nf));
  // Coordinates relative to the centroid keep float precision near 1e-5 mm.
  const Eigen::RowVector3d centre = mesh.V.colwise().mean();
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    for (int k = 0; k < 3; ++k) vb[3 * v + k] = static_cast<float>(mesh.V(v, k) - centre[k]);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      ib[3 * f + static_cast<std::size_t>(k)] = static_cast<unsigned>(mesh.F(static_cast<Eigen::Index>(f), k));
  rtcCommitGeometry(geom);
  rtcAttachGeometry(e.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(e.scene);

  const std::vector<Eigen::Vector3f> dirs = fibonacci_directions(directions);
  std::vector<char> visible(nf, 0);
  long long cast = 0;
#pragma omp parallel for schedule(dynamic, 1024) reduction(+ : cast)
  for (long fi = 0; fi < static_cast<long>(nf); ++fi) {
    if (min_visibility <= 0.0) {  // every face passes, rays or not
      visible[static_cast<std::size_t>(fi)] = 1;
      continue;
    }
    const auto f = static_cast<Eigen::Index>(fi);
    const Eigen::Vector3f a(vb + 3 * mesh.F(f, 0)), b(vb + 3 * mesh.F(f, 1)), c(vb + 3 * mesh.F(f, 2));
    Eigen::Vector3f n = (b - a).cross(c - a);
    const float len = n.norm();
    if (len <= 0.0f) continue;
    n /= len;
    const Eigen::Vector3f o = (a + b + c) / 3.0f;
    const float offset = kRayOffset * std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    int front = 0;
    for (const Eigen::Vector3f& d : dirs) front += d.dot(n) > 0.0f ? 1 : 0;
    if (front == 0) continue;
    // open / front >= min_visibility, decided by the first rays that settle it.
    const auto needed = static_cast<int>(std::ceil(min_visibility * front - 1e-9));
    int open = 0, closed = 0;
    for (const Eigen::Vector3f& d : dirs) {
      if (open >= needed || front - closed < needed) break;
      if (d.dot(n) <= 0.0f) continue;
      RTCRay ray{};
      const Eigen::Vector3f start = o + offset * n;
      ray.org_x = start.x();
      ray.org_y = start.y();
      ray.org_z = start.z();
      ray.dir_x = d.x();
      ray.dir_y = d.y();
      ray.dir_z = d.z();
      ray.tnear = offset;
      ray.tfar = std::numeric_limits<float>::infinity();
      ray.mask = 0xFFFFFFFFu;
      rtcOccluded1(e.scene, &ctx, &ray);
      ++(ray.tfar >= 0.0f ? open : closed);  // tfar = -inf marks an occluded ray
    }
    cast += open + closed;
    visible[static_cast<std::size_t>(fi)] = open >= needed ? 1 : 0;
  }
  rays = cast;
  return visible;
}

// Keeps only the largest face-connected component of `keep`; returns the
// faces dropped.
long long keep_largest(const std::vector<std::array<int, 3>>& neighbours, std::vector<char>& keep) {
  int count = 0;
  const std::vector<int> label = surface_detail::face_components(neighbours, keep, count);
  std::vector<long long> size(static_cast<std::size_t>(count), 0);
  for (std::size_t f = 0; f < keep.size(); ++f)
    if (label[f] >= 0) ++size[static_cast<std::size_t>(label[f])];
  const int best = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  long long dropped = 0;
  for (std::size_t f = 0; f < keep.size(); ++f)
    if (keep[f] && label[f] != best) {
      keep[f] = 0;
      ++dropped;
    }
  return dropped;
}

// Puts back shallow rejected regions (creases, dimples): every rejected
// region whose vertices all lie within depth_mm of the kept surface.
// Returns the faces put back.
long long readmit_shallow(const Mesh& mesh, const std::vector<std::array<int, 3>>& neighbours, std::vector<char>& keep,
                          double depth_mm) {
  const std::size_t nf = keep.size();
  std::vector<char> rejected(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) rejected[f] = keep[f] ? 0 : 1;
  int count = 0;
  const std::vector<int> label = surface_detail::face_components(neighbours, rejected, count);
  std::vector<char> kept_vertex(static_cast<std::size_t>(mesh.V.rows()), 0);
  for (std::size_t f = 0; f < nf; ++f)
    if (keep[f])
      for (int k = 0; k < 3; ++k) kept_vertex[static_cast<std::size_t>(mesh.F(static_cast<Eigen::Index>(f), k))] = 1;
  MatrixX3d kept_points(std::count(kept_vertex.begin(), kept_vertex.end(), 1), 3);
  Eigen::Index row = 0;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (kept_vertex[static_cast<std::size_t>(v)]) kept_points.row(row++) = mesh.V.row(v);
  const KdTree tree(kept_points);
  // Depth of a region = its vertex farthest from the kept surface; a region
  // is abandoned as soon as one vertex is too deep (the inner shells).
  std::vector<double> depth(static_cast<std::size_t>(count), 0.0);
  std::vector<char> seen(static_cast<std::size_t>(mesh.V.rows()), 0);
  for (std::size_t f = 0; f < nf; ++f) {
    if (label[f] < 0) continue;
    double& d = depth[static_cast<std::size_t>(label[f])];
    if (d > depth_mm) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.F(static_cast<Eigen::Index>(f), k);
      if (seen[static_cast<std::size_t>(v)]) continue;
      seen[static_cast<std::size_t>(v)] = 1;
      const Eigen::Vector3d p = mesh.V.row(v);
      d = std::max(d, std::sqrt(tree.nearest(p.data()).second));
    }
  }
  long long readmitted = 0;
  for (std::size_t f = 0; f < nf; ++f)
    if (label[f] >= 0 && depth[static_cast<std::size_t>(label[f])] <= depth_mm) {
      keep[f] = 1;
      ++readmitted;
    }
  return readmitted;
}

}  // namespace

Mesh outer_shell(const Mesh& mesh, const OuterShellOptions& options, OuterShellReport* report) {
  OuterShellReport rep;
  const auto nf = static_cast<std::size_t>(mesh.F.rows());
  if (nf == 0) throw InputError("the mesh has no faces");
  if (options.directions < 4 || options.directions > 4096)
    throw InputError("directions must be 4..4096", ErrorContext("", "", "[outer_shell] directions"));
  if (!options.enabled) {
    if (report) *report = rep;
    return mesh;
  }
  // Faces bright enough, then their largest component.
  std::vector<char> keep = face_visible(mesh, options.directions, options.min_visibility, rep.rays);
  rep.faces_rejected = static_cast<long long>(std::count(keep.begin(), keep.end(), 0));
  if (rep.faces_rejected == static_cast<long long>(nf))
    throw ComputationError("no face is visible from outside", ErrorContext("", "", "[outer_shell] min_visibility"),
                           "check that the mesh is oriented outward, or lower min_visibility");
  const std::vector<std::array<int, 3>> neighbours = surface_detail::face_neighbours(mesh.F);
  rep.faces_disconnected = keep_largest(neighbours, keep);
  if (options.readmit_depth_mm > 0.0)
    rep.faces_readmitted = readmit_shallow(mesh, neighbours, keep, options.readmit_depth_mm);
  rep.faces_disconnected += keep_largest(neighbours, keep);
  Mesh out = surface_detail::submesh(mesh, keep);
  if (report) *report = rep;
  return out;
}

}  // namespace cranio
