// A static 3-D KD-tree over the rows of a #points x 3 matrix (nanoflann,
// kept out of this header). Queries are thread-safe.
#pragma once

#include <cranio/core/mesh.h>

#include <memory>
#include <utility>
#include <vector>

namespace cranio {

class KdTree {
 public:
  // `points` must outlive the tree and must not change while it is used.
  explicit KdTree(const MatrixX3d& points);
  ~KdTree();
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  // Points within sqrt(radius2) of q: (index, squared distance), unsorted.
  void radius(const double* q, double radius2, std::vector<std::pair<unsigned, double>>& out) const;
  // Nearest point: (index, squared distance).
  [[nodiscard]] std::pair<unsigned, double> nearest(const double* q) const;
  // The k nearest points, closest first; returns how many were found.
  std::size_t knn(const double* q, std::size_t k, unsigned* indices, double* squared_distances) const;
  // The k nearest points (index, squared distance), closest first and ties
  // by index, by radius search: from radius2_hint (> 0), doubled until k
  // points are in reach. Far faster than knn() for k in the hundreds
  // (nanoflann's k-nearest set inserts in O(k)); the result does not depend
  // on the hint. Returns the k-th's squared distance, a good hint for a
  // nearby query. A tree of fewer than k points gives them all.
  double knn_by_radius(const double* q, std::size_t k, double radius2_hint,
                       std::vector<std::pair<unsigned, double>>& out) const;
  // Squared distance from a point of the tree to its nearest other point.
  [[nodiscard]] double nearest_other(const double* q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cranio
