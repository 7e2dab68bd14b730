// Closest points on a triangle mesh: KD-tree over the vertices, then the
// exact point-triangle projection over the faces around the nearest few
// vertices. Exact for well-shaped meshes where the closest face touches one
// of those vertices; all coordinates in the mesh's frame, mm.
#pragma once

#include <cranio/core/kd_tree.h>
#include <cranio/core/mesh.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cranio {

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision
// Detection, 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c);

class ClosestPoint {
 public:
  // `mesh` must outlive this object. `candidates`: nearest vertices whose
  // faces are searched.
  explicit ClosestPoint(const Mesh& mesh, std::size_t candidates = 8);
  // The closest point of the mesh to p.
  [[nodiscard]] Eigen::Vector3d operator()(const Eigen::Vector3d& p) const;

  struct Hit {
    Eigen::Vector3d point;
    int face = -1;             // -1: a vertex with no faces
    bool on_boundary = false;  // on an edge used by one face (or its end): p lies beyond an open rim
  };
  [[nodiscard]] Hit nearest(const Eigen::Vector3d& p) const;

 private:
  [[nodiscard]] bool on_boundary(int face, int region) const;
  const Mesh& mesh_;
  // Only vertices that belong to a face are searched: an isolated vertex
  // (common in scans) is not surface, and must not capture the query.
  std::vector<int> used_;
  MatrixX3d used_points_;
  KdTree tree_;
  // Faces around each vertex, flat: faces_[face_start_[v] .. face_start_[v + 1]).
  std::vector<int> face_start_, faces_;
  std::vector<std::uint64_t> boundary_edges_;  // sorted keys of the edges used by one face
  std::vector<char> boundary_vertex_;
  std::size_t candidates_;
};

}  // namespace cranio
