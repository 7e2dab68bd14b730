// Block-mean downsampling of a volume onto a coarser working grid: each new
// voxel is the mean of f_i x f_j x f_k old ones and sits at their centre.
#include <cranio/core/error.h>
#include <cranio/segmentation.h>

#include <algorithm>
#include <cmath>

namespace cranio {

WorkingGrid working_grid(const Volume& v, const WorkingGridOptions& o) {
  if (!(o.spacing_mm >= 0.0))
    throw InputError("spacing_mm must be 0 (the series' grid) or positive",
                     ErrorContext("", "", "[ingest.working_grid] spacing_mm"));
  WorkingGrid out;
  for (int d = 0; d < 3; ++d) {
    const auto u = static_cast<std::size_t>(d);
    // The small tolerance keeps 0.4 mm x 2 = 0.8 mm a factor of 2 in floats.
    const int f = o.spacing_mm > 0.0 ? static_cast<int>(std::floor(o.spacing_mm / v.spacing[d] + 1e-6)) : 1;
    out.factors[u] = std::clamp(f, 1, std::max(1, v.size[u]));
  }
  if (out.factors == std::array<int, 3>{1, 1, 1}) return out;  // the input is the working grid: no copy
  Volume& w = out.volume;
  const Eigen::Vector3d f(out.factors[0], out.factors[1], out.factors[2]);
  for (int d = 0; d < 3; ++d)
    w.size[static_cast<std::size_t>(d)] =
        v.size[static_cast<std::size_t>(d)] / out.factors[static_cast<std::size_t>(d)];
  w.spacing = v.spacing.cwiseProduct(f);
  w.direction = v.direction;
  w.origin = v.point(0.5 * (f - Eigen::Vector3d::Ones()));  // the first block's centre
  w.voxels.assign(w.num_voxels(), 0.0f);
  const int fi = out.factors[0], fj = out.factors[1], fk = out.factors[2];
  const double scale = 1.0 / (static_cast<double>(fi) * fj * fk);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < w.size[2]; ++k)
    for (int j = 0; j < w.size[1]; ++j)
      for (int i = 0; i < w.size[0]; ++i) {
        double sum = 0.0;
        for (int c = 0; c < fk; ++c)
          for (int b = 0; b < fj; ++b) {
            const float* row = &v.voxels[v.index(i * fi, j * fj + b, k * fk + c)];
            for (int a = 0; a < fi; ++a) sum += row[a];
          }
        w.voxels[w.index(i, j, k)] = static_cast<float>(sum * scale);
      }
  return out;
}

}  // namespace cranio
