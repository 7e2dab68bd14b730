// Otsu's threshold (1979): the level that maximises the between-class
// variance of a 256-bin histogram. Used for volumes whose units are not HU.
#include <cranio/core/error.h>
#include <cranio/segmentation.h>
#include <algorithm>

namespace cranio {

double otsu_threshold(const std::vector<float>& values) {
  if (values.empty()) throw InputError("empty volume");
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double lo = *lo_it, hi = *hi_it;
  if (!(hi > lo)) throw InputError("the volume is constant: no threshold separates anything");
  constexpr int kBins = 256;
  std::vector<double> hist(kBins, 0.0);
  const double scale = kBins / (hi - lo);
  for (float x : values) hist[static_cast<std::size_t>(std::min(kBins - 1, static_cast<int>((x - lo) * scale)))] += 1.0;
  double total = 0.0, sum = 0.0;
  for (int b = 0; b < kBins; ++b) {
    total += hist[static_cast<std::size_t>(b)];
    sum += b * hist[static_cast<std::size_t>(b)];
  }
  // Between an empty run of bins the criterion is flat: take the middle of
  // the plateau, not its first bin, so well-separated modes split half-way.
  double w0 = 0.0, sum0 = 0.0, best = -1.0;
  int best_bin = 0, best_last = 0;
  for (int b = 0; b < kBins - 1; ++b) {
    w0 += hist[static_cast<std::size_t>(b)];
    sum0 += b * hist[static_cast<std::size_t>(b)];
    const double w1 = total - w0;
    if (w0 <= 0.0 || w1 <= 0.0) continue;
    const double m0 = sum0 / w0, m1 = (sum - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best * (1.0 + 1e-12)) {
      best = between;
      best_bin = best_last = b;
    } else if (between >= best * (1.0 - 1e-12)) {
      best_last = b;
    }
  }
  return lo + (0.5 * (best_bin + best_last) + 1.0) / scale;  // upper edge of the background bins
}

}  // namespace cranio
