// Histogram heat maps through VTK's PNG writer (no rendering, no display).
#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <cranio/report.h>
#include <algorithm>

#include "png_file.h"

namespace cranio {

std::pair<int, int> write_histogram_png(const NormalHistogram& h, const std::filesystem::path& path,
                                        const HeatmapOptions& o) {
  if (o.cell_px < 1 || o.grid_px < 0) throw InputError("cell_px must be >= 1 and grid_px >= 0", {{}, {}, "[report]"});
  const int step = o.cell_px + o.grid_px;
  const int width = h.azimuth_bins * step + o.grid_px, height = h.elevation_bins * step + o.grid_px;
  const double peak = h.weight.size() ? h.weight.maxCoeff() : 0.0;
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* px = static_cast<unsigned char*>(image->GetScalarPointer());
  std::fill(px, px + 3 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 40);  // grid colour
  // VTK images start at the bottom row, so elevation bin 0 is drawn first.
  for (int e = 0; e < h.elevation_bins; ++e)
    for (int a = 0; a < h.azimuth_bins; ++a) {
      const Eigen::Vector3d rgb = false_color(peak > 0 ? h.weight(e, a) / peak : 0.0) * 255.0;
      for (int y = 0; y < o.cell_px; ++y)
        for (int x = 0; x < o.cell_px; ++x) {
          const std::size_t i =
              3 * (static_cast<std::size_t>(o.grid_px + e * step + y) * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(o.grid_px + a * step + x));
          for (int c = 0; c < 3; ++c) px[i + static_cast<std::size_t>(c)] = static_cast<unsigned char>(rgb[c] + 0.5);
        }
    }
  report_detail::write_png(image, path);
  return {width, height};
}

}  // namespace cranio
