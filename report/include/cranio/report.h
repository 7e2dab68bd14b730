// The report stage: pictures of comparison results. Images are written as
// PNG (8-bit RGB). Surface renderings use VTK offscreen; Debian's VTK needs
// an X display for that, so on a headless machine run under `xvfb-run`.
#pragma once

#include <cranio/compare.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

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

enum class ColourMap {
  ThesisFalseColour,  // formula 3.10 over [0, 1] (curvature maps, DC maps)
  Diverging,          // blue - white - red, symmetric about 0 (signed distance, z-scores)
};

struct RenderOptions {
  int width = 800;  // pixels
  int height = 800;
  // Any of front, back, left, right, top (head frame: +x left, +y superior, +z anterior).
  std::vector<std::string> views{"front", "back", "left", "right", "top"};
  ColourMap colours = ColourMap::ThesisFalseColour;
  double range_min = 0.0;  // value shown by the first colour; Diverging uses -max(|min|, |max|) .. +
  double range_max = 1.0;
  std::string title;  // colour-bar title, e.g. "c(H)" or "signed distance (mm)"

  template <class V>
  void visit(V& v) {
    v("width", width);
    v("height", height);
  }
};

// Section [report], with [report.render] and [report.heatmap]: how the
// comparison's pictures are drawn.
struct ReportOptions {
  // z-score maps are coloured over [-z_clamp, +z_clamp]; beyond reads as the end colour.
  double z_clamp = 3.0;
  RenderOptions render;
  HeatmapOptions heatmap;

  template <class V>
  void visit(V& v) {
    v("z_clamp", z_clamp);
  }
  template <class S>
  void subsections(S& s) {
    s.section("render", render);
    s.section("heatmap", heatmap);
  }
};

struct RenderResult {
  std::vector<std::filesystem::path> files;  // one PNG per view: <prefix>_<view>.png
  bool rendered = false;
  std::string skipped_reason;  // why nothing was rendered (no X display)
};

// Renders `mesh` (in the head frame, mm) coloured by per-vertex `values`,
// with a colour bar, once per view. Without an X display nothing is drawn
// and skipped_reason says so: pictures are optional, numbers are not.
RenderResult render_views(const Mesh& mesh, const Eigen::VectorXd& values, const std::filesystem::path& prefix,
                          const RenderOptions& options = {});

// A self-contained HTML page for the surgeon: facts, tables and figure
// groups (images referenced by path relative to the page). Text is escaped.
struct HtmlTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};
struct HtmlFigureGroup {
  std::string caption;
  std::vector<std::string> images;  // relative paths
};
struct HtmlReport {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;  // label, value
  std::vector<HtmlTable> tables;
  std::vector<HtmlFigureGroup> figures;
  std::string note;  // e.g. why pictures are missing
};
// Written atomically.
void write_html_report(const HtmlReport& report, const std::filesystem::path& path);

}  // namespace cranio
