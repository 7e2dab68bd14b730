// The report's colour maps, one definition for the static pictures, the SVG
// plots and the 3D viewer (which receives them as 256-entry tables).
#include <cranio/report.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace cranio {
namespace {

using Rgb = std::array<double, 3>;

// Piecewise-linear through evenly spaced stops.
template <std::size_t N>
Eigen::Vector3d through(const std::array<Rgb, N>& stops, double t) {
  const double x = t * static_cast<double>(N - 1);
  const auto i = std::min(static_cast<std::size_t>(x), N - 2);
  const double f = x - static_cast<double>(i);
  Eigen::Vector3d c;
  for (int k = 0; k < 3; ++k) c[k] = (1.0 - f) * stops[i][k] + f * stops[i + 1][k];
  return c;
}

// Viridis (van der Walt & Smith, matplotlib), sampled at 9 stops: readable
// with every common colour-vision deficiency and in grey.
constexpr std::array<Rgb, 9> kViridis{{{0.267, 0.005, 0.329},
                                       {0.279, 0.175, 0.483},
                                       {0.230, 0.322, 0.546},
                                       {0.173, 0.449, 0.558},
                                       {0.128, 0.567, 0.551},
                                       {0.153, 0.683, 0.502},
                                       {0.369, 0.789, 0.383},
                                       {0.678, 0.864, 0.190},
                                       {0.993, 0.906, 0.144}}};

// ColorBrewer PuOr (purple - white - orange), 7 stops: a diverging map that
// stays two-hued for red-green deficiencies.
constexpr std::array<Rgb, 7> kPurpleOrange{{{0.329, 0.153, 0.533},
                                            {0.600, 0.557, 0.765},
                                            {0.847, 0.855, 0.922},
                                            {0.969, 0.969, 0.969},
                                            {0.996, 0.878, 0.714},
                                            {0.945, 0.639, 0.251},
                                            {0.702, 0.345, 0.024}}};

}  // namespace

Eigen::Vector3d palette_colour(Palette palette, MapKind kind, double t) {
  t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.5;
  if (palette == Palette::ColourBlindSafe)
    return kind == MapKind::Sequential ? through(kViridis, t) : through(kPurpleOrange, t);
  if (kind == MapKind::Sequential) return false_color(t);  // thesis 3.10: blue - green - red
  // Blue (inside / below the norm) - white - red (outside / above).
  return t < 0.5 ? Eigen::Vector3d(2 * t, 2 * t, 1.0) : Eigen::Vector3d(1.0, 2 * (1 - t), 2 * (1 - t));
}

}  // namespace cranio
