// Exact squared Euclidean distance transform with per-axis weights
// (Felzenszwalb & Huttenlocher, "Distance transforms of sampled functions",
// 2012): one lower-envelope-of-parabolas pass per axis, parallel over lines.
#include <cmath>
#include <limits>

#include "segmentation_internal.h"

namespace cranio::segmentation_detail {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// 1-D pass over n samples f[0..n) with stride; w = squared step length.
void pass_1d(float* data, std::size_t stride, int n, double w, std::vector<float>& f, std::vector<float>& d,
             std::vector<int>& v, std::vector<double>& z) {
  for (int q = 0; q < n; ++q) f[static_cast<std::size_t>(q)] = data[static_cast<std::size_t>(q) * stride];
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const double fq = f[static_cast<std::size_t>(q)];
    if (!std::isfinite(fq)) continue;
    double s = 0.0;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      const double fp = f[static_cast<std::size_t>(p)];
      // Intersection of the parabolas rooted at p and q (in index units).
      s = ((fq + w * q * q) - (fp + w * p * p)) / (2.0 * w * (q - p));
      if (s <= z[static_cast<std::size_t>(k)]) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
    z[static_cast<std::size_t>(k) + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) data[static_cast<std::size_t>(q) * stride] = kInf;
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    d[static_cast<std::size_t>(q)] = static_cast<float>(w * (q - p) * (q - p) + f[static_cast<std::size_t>(p)]);
  }
  for (int q = 0; q < n; ++q) data[static_cast<std::size_t>(q) * stride] = d[static_cast<std::size_t>(q)];
}

}  // namespace

std::vector<float> squared_distance_transform(const std::vector<std::uint8_t>& sites, const std::array<int, 3>& size,
                                              const std::array<double, 3>& weights) {
  const std::size_t nx = static_cast<std::size_t>(size[0]), ny = static_cast<std::size_t>(size[1]),
                    nz = static_cast<std::size_t>(size[2]);
  std::vector<float> g(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) g[i] = sites[i] ? 0.0f : kInf;
  const std::size_t strides[3] = {1, nx, nx * ny};
  const std::size_t lengths[3] = {nx, ny, nz};
  for (int axis = 0; axis < 3; ++axis) {
    const std::size_t n = lengths[axis];
    const std::size_t lines = sites.size() / n;
    const std::size_t stride = strides[axis];
#pragma omp parallel
    {
      std::vector<float> f(n), d(n);
      std::vector<int> v(n);
      std::vector<double> z(n + 1);
#pragma omp for schedule(static)
      for (long line = 0; line < static_cast<long>(lines); ++line) {
        // Start index of the line: decompose `line` over the two other axes.
        const auto l = static_cast<std::size_t>(line);
        std::size_t start = 0;
        if (axis == 0) start = l * nx;
        if (axis == 1) start = (l / nx) * nx * ny + (l % nx);
        if (axis == 2) start = l;
        pass_1d(g.data() + start, stride, static_cast<int>(n), weights[static_cast<std::size_t>(axis)], f, d, v, z);
      }
    }
  }
  return g;
}

}  // namespace cranio::segmentation_detail
