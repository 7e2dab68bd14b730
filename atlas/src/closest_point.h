// Closest points on a triangle mesh: KD-tree over the vertices, then the
// exact point-triangle projection over the faces around the nearest few.
#pragma once

#include <cranio/core/kd_tree.h>
#include <cranio/core/mesh.h>

#include <memory>
#include <vector>

namespace cranio::atlas_detail {

class ClosestPoint {
 public:
  explicit ClosestPoint(const Mesh& mesh);
  // The closest point of the mesh to p (mm).
  [[nodiscard]] Eigen::Vector3d operator()(const Eigen::Vector3d& p) const;

 private:
  const Mesh& mesh_;
  KdTree tree_;
  std::vector<std::vector<int>> faces_of_;
};

}  // namespace cranio::atlas_detail
