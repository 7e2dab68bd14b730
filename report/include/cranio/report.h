// The report stage: pictures of comparison results. Images are written
// atomically as PNG (8-bit RGB). Curvature renderings and the HTML report
// join this header with the rest of issue 5.
#pragma once

#include <cranio/compare.h>

#include <filesystem>

namespace cranio {

struct HeatmapOptions {
  int cell_px = 32;  // pixels per histogram bin
  int grid_px = 1;   // dark grid line between bins
  template <class V>
  void visit(V& v) {
    v("cell_px", cell_px);
    v("grid_px", grid_px);
  }
};

// The normal histogram as a false-colour heat map (thesis Figure 3.7):
// azimuth -180..180 degrees left to right, elevation -90..90 degrees bottom
// to top (thesis frame), bin weight / maximum weight through formula 3.10.
// Returns the image size in pixels (width, height).
std::pair<int, int> write_histogram_png(const NormalHistogram& histogram, const std::filesystem::path& path,
                                        const HeatmapOptions& options = {});

}  // namespace cranio
