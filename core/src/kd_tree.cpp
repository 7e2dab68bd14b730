#include <cranio/core/kd_tree.h>

#include <nanoflann.hpp>

#include <algorithm>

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

double KdTree::knn_by_radius(const double* q, std::size_t k, double radius2_hint,
                             std::vector<std::pair<unsigned, double>>& out) const {
  const std::size_t n = impl_->adaptor.kdtree_get_point_count();
  k = std::min(k, n);
  if (k == 0) {
    out.clear();
    return 0.0;
  }
  double r2 = radius2_hint > 0 ? radius2_hint : 1.0;
  for (radius(q, r2, out); out.size() < k; radius(q, r2, out)) r2 *= 2.0;
  // Closest first, ties by index: the order must not depend on the hint
  // (the radius search's order does), or a fit over the points would differ
  // in its last bits from run to run.
  const auto closer = [](const auto& a, const auto& b) {
    return a.second < b.second || (a.second == b.second && a.first < b.first);
  };
  const auto kth = out.begin() + static_cast<std::ptrdiff_t>(k - 1);
  std::nth_element(out.begin(), kth, out.end(), closer);
  out.resize(k);
  std::sort(out.begin(), out.end(), closer);
  return out.back().second;
}

double KdTree::nearest_other(const double* q) const {
  unsigned idx[2];
  double d2[2] = {0.0, 0.0};
  impl_->index.knnSearch(q, 2, idx, d2);
  return d2[1];
}

}  // namespace cranio
