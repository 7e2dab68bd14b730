#include <cranio/core/kd_tree.h>

#include <nanoflann.hpp>

namespace cranio {
namespace {

class Adaptor {
 public:
  explicit Adaptor(const MatrixX3d& P) : P_(P) {}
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

using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>, Adaptor, 3, unsigned>;

}  // namespace

struct KdTree::Impl {
  explicit Impl(const MatrixX3d& P) : adaptor(P), index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    index.buildIndex();
  }
  Adaptor adaptor;
  Index index;
};

KdTree::KdTree(const MatrixX3d& points) : impl_(std::make_unique<Impl>(points)) {}
KdTree::~KdTree() = default;

void KdTree::radius(const double* q, double radius2, std::vector<std::pair<unsigned, double>>& out) const {
  out.clear();
  impl_->index.radiusSearch(q, radius2, out, nanoflann::SearchParams(32, 0.0f, false));
}

std::pair<unsigned, double> KdTree::nearest(const double* q) const {
  unsigned idx = 0;
  double d2 = 0.0;
  impl_->index.knnSearch(q, 1, &idx, &d2);
  return {idx, d2};
}

std::size_t KdTree::knn(const double* q, std::size_t k, unsigned* indices, double* squared_distances) const {
  return impl_->index.knnSearch(q, k, indices, squared_distances);
}

double KdTree::nearest_other(const double* q) const {
  unsigned idx[2];
  double d2[2] = {0.0, 0.0};
  impl_->index.knnSearch(q, 2, idx, d2);
  return d2[1];
}

}  // namespace cranio
