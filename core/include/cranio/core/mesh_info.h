// Topology and size measures of a triangle mesh (the `cranio mesh info` report).
#pragma once

#include <cranio/core/mesh.h>

#include <optional>
#include <string>

namespace cranio {

struct MeshInfo {
  Eigen::Index vertices = 0;
  Eigen::Index faces = 0;
  Eigen::Index components = 0;          // face-connected components
  Eigen::Index isolated_vertices = 0;   // vertices used by no face
  Eigen::Index edges = 0;               // unique undirected edges
  Eigen::Index boundary_edges = 0;      // edges with exactly one face
  Eigen::Index non_manifold_edges = 0;  // edges with three or more faces
  Eigen::Index degenerate_faces = 0;    // repeated index or zero area
  Eigen::Index inconsistent_edges = 0;  // interior edges whose two faces disagree in orientation
  double area_mm2 = 0.0;
  std::optional<double> volume_mm3;  // enclosed volume; only for closed, manifold meshes
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  double mean_edge_length_mm = 0.0;

  [[nodiscard]] bool closed() const { return faces > 0 && boundary_edges == 0 && non_manifold_edges == 0; }
};

// Degenerate: a face with a repeated vertex index, or with area below
// relative_area_eps times the squared mean edge length.
struct MeshInfoOptions {
  double relative_area_eps = 1e-12;  // dimensionless, times (mean edge length)^2

  template <class V>
  void visit(V& v) {
    v("relative_area_eps", relative_area_eps);
  }
};

MeshInfo mesh_info(const Mesh& mesh, const MeshInfoOptions& options = {});

// Sum of triangle areas (mm^2) and signed enclosed volume (mm^3, positive for
// outward-oriented closed meshes; meaningless for open meshes).
double surface_area(const Mesh& mesh);
double signed_volume(const Mesh& mesh);

// Area-weighted centroid of the faces (the same point for any sampling of
// the surface), mesh frame; `area` receives the total area, mm^2. Zero for a
// mesh without area.
Eigen::Vector3d area_centroid(const Mesh& mesh, double* area = nullptr);

// Principal axes of a point set: columns in decreasing variance, made
// right-handed (det +1); `centroid` receives the mean. Frame of the points.
Eigen::Matrix3d principal_axes(const MatrixX3d& points, Eigen::Vector3d* centroid = nullptr);

// A head in mm spans 50-1000 mm along its bounding-box diagonal; anything
// outside is another unit (m, cm) or not a head. Throws InputError with the
// given role (docs: ErrorContext::role), also for NaN or infinite coordinates.
struct HeadSizeLimits {
  double min_diagonal_mm = 50.0;
  double max_diagonal_mm = 1000.0;
};
void require_head_in_mm(const Mesh& mesh, const std::string& role, const HeadSizeLimits& limits = {});

}  // namespace cranio
