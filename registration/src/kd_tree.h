// Private: a static 3-D KD-tree over a row-major #points x 3 matrix (nanoflann).
#pragma once

#include <cranio/core/mesh.h>

#include <nanoflann.hpp>
#include <utility>
#include <vector>

namespace cranio::reg {

class PointCloudAdaptor {
 public:
  explicit PointCloudAdaptor(const MatrixX3d& P) : P_(P) {}
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(P_.rows()); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return P_(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }

 private:
  const MatrixX3d& P_;
};

class KdTree {
 public:
  // `points` must outlive the tree and must not change.
  explicit KdTree(const MatrixX3d& points)
      : adaptor_(points), index_(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    index_.buildIndex();
  }
  // Indices and squared distances of the points within sqrt(radius2) of q.
  void radius(const double* q, double radius2, std::vector<std::pair<unsigned, double>>& out) const {
    out.clear();
    nanoflann::SearchParams params(32, 0.0f, false);
    index_.radiusSearch(q, radius2, out, params);
  }
  // Squared distance from a point of the tree to its nearest other point.
  [[nodiscard]] double nearest_other(const double* q) const {
    unsigned idx[2];
    double d2[2];
    index_.knnSearch(q, 2, idx, d2);
    return d2[1];
  }
  // Nearest point: index and squared distance.
  std::pair<unsigned, double> nearest(const double* q) const {
    unsigned idx = 0;
    double d2 = 0.0;
    index_.knnSearch(q, 1, &idx, &d2);
    return {idx, d2};
  }

 private:
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointCloudAdaptor>,
                                                    PointCloudAdaptor, 3, unsigned>;
  PointCloudAdaptor adaptor_;
  Index index_;
};

}  // namespace cranio::reg
