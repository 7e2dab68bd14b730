// Exact squared Euclidean distance transform with per-axis weights
// (Felzenszwalb & Huttenlocher, "Distance transforms of sampled functions",
// 2012): one lower-envelope-of-parabolas pass per axis, parallel over lines.
#include <algorithm>
#include <cmath>
#include <limits>

#include "distance_transform.h"

namespace cranio::segmentation_detail {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kBlock = 16;  // lines per gathered block: 16 floats = one 64-byte cache line

// Scratch of one thread: the envelope of one line, and a block of lines
// gathered from a strided axis.
struct Scratch {
  std::vector<float> f;
  std::vector<int> v;
  std::vector<double> z;
  std::vector<float> block;
  explicit Scratch(std::size_t n) : f(n), v(n), z(n + 1), block(kBlock * n) {}
};

// 1-D pass over the n contiguous samples of `data`, in place; w = squared
// step length; results above max2 become +inf. A zero between two zeros
// roots no parabola: beyond the run of zeros the run's ends are nearer,
// inside it the sample itself is 0. So a mask's interior costs no division.
void pass_1d(float* data, int n, double w, float max2, Scratch& scratch) {
  std::vector<float>& f = scratch.f;
  std::vector<int>& v = scratch.v;
  std::vector<double>& z = scratch.z;
  std::copy(data, data + n, f.begin());
  const auto at = [&](int i) { return f[static_cast<std::size_t>(i)]; };
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const double fq = at(q);
    if (!std::isfinite(fq)) continue;
    if (fq == 0.0 && q > 0 && q + 1 < n && at(q - 1) == 0.0f && at(q + 1) == 0.0f) continue;
    double s = 0.0;
    while (k >= 0) {
      const int p = v[static_cast<std::size_t>(k)];
      const double fp = at(p);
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
    std::fill(data, data + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(j) + 1] < q) ++j;
    const int p = v[static_cast<std::size_t>(j)];
    const float d = std::min(at(q), static_cast<float>(w * (q - p) * (q - p) + at(p)));
    data[q] = d > max2 ? kInf : d;
  }
}

// `count` (<= kBlock) lines of a strided axis whose starts are adjacent in
// memory: gathered into contiguous rows, passed, scattered back, so that
// every load and store uses whole cache lines.
void pass_block(float* data, std::size_t stride, int n, int count, double w, float max2, Scratch& s) {
  const auto un = static_cast<std::size_t>(n);
  for (std::size_t q = 0; q < un; ++q)
    for (int b = 0; b < count; ++b)
      s.block[static_cast<std::size_t>(b) * un + q] = data[q * stride + static_cast<std::size_t>(b)];
  for (int b = 0; b < count; ++b) pass_1d(s.block.data() + static_cast<std::size_t>(b) * un, n, w, max2, s);
  for (std::size_t q = 0; q < un; ++q)
    for (int b = 0; b < count; ++b)
      data[q * stride + static_cast<std::size_t>(b)] = s.block[static_cast<std::size_t>(b) * un + q];
}

}  // namespace

std::vector<float> squared_distance_transform(const std::vector<std::uint8_t>& sites, const std::array<int, 3>& size,
                                              const std::array<double, 3>& weights, float max2) {
  const std::size_t nx = static_cast<std::size_t>(size[0]), ny = static_cast<std::size_t>(size[1]),
                    nz = static_cast<std::size_t>(size[2]);
  std::vector<float> g(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) g[i] = sites[i] ? 0.0f : kInf;
  const std::size_t lengths[3] = {nx, ny, nz};
  const double* w = weights.data();
  // Axis 0: contiguous lines.
#pragma omp parallel
  {
    Scratch s(nx);
#pragma omp for schedule(static)
    for (long line = 0; line < static_cast<long>(ny * nz); ++line)
      pass_1d(g.data() + static_cast<std::size_t>(line) * nx, static_cast<int>(nx), w[0], max2, s);
  }
  // Axes 1 and 2 in blocks of lines adjacent along x: axis 1's lines start
  // at z nx ny + x (blocks of x within each z), axis 2's at y nx + x.
  for (int axis = 1; axis < 3; ++axis) {
    const std::size_t n = lengths[axis];
    // The line stride; also the number of line starts, adjacent in memory,
    // per outer step.
    const std::size_t stride = axis == 1 ? nx : nx * ny;
    const std::size_t outer = axis == 1 ? nz : 1;
    const std::size_t blocks_per_outer = (stride + kBlock - 1) / kBlock;
#pragma omp parallel
    {
      Scratch s(n);
#pragma omp for schedule(static)
      for (long block = 0; block < static_cast<long>(outer * blocks_per_outer); ++block) {
        const std::size_t o = static_cast<std::size_t>(block) / blocks_per_outer;
        const std::size_t first = static_cast<std::size_t>(block) % blocks_per_outer * kBlock;
        const int count = static_cast<int>(std::min<std::size_t>(kBlock, stride - first));
        pass_block(g.data() + o * nx * ny + first, stride, static_cast<int>(n), count, w[axis], max2, s);
      }
    }
  }
  return g;
}

}  // namespace cranio::segmentation_detail
