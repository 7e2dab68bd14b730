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

// ---------------------------------------------------------------------------
// Palettes. Sequential maps (c(H), DC) use the thesis's false colour 3.10
// or, colour-blind safe, viridis; signed maps (distances, z-scores) use
// blue - white - red or, colour-blind safe, purple - white - orange.

enum class Palette { Thesis, ColourBlindSafe };
enum class MapKind { Sequential, Diverging };
// RGB in [0, 1] at t in [0, 1] (clamped).
Eigen::Vector3d palette_colour(Palette palette, MapKind kind, double t);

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
  std::string title;                  // colour-bar title, e.g. "c(H)" or "signed distance (mm)"
  Palette palette = Palette::Thesis;  // from [report.html] palette

  template <class V>
  void visit(V& v) {
    v("width", width);
    v("height", height);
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

// ---------------------------------------------------------------------------
// Plots as inline SVG (no scripts: they print and render anywhere).

// A band of the normal histogram, outlined and labelled on its heat map.
struct HistogramBand {
  std::string label;                                      // "LAFS"
  double az_min = 0, az_max = 0, el_min = 0, el_max = 0;  // degrees, thesis frame
};
// The histogram as a heat map, azimuth -180..180 left to right, elevation
// -90..90 bottom to top, weight / maximum weight through the palette.
std::string histogram_svg(const NormalHistogram& histogram, const std::vector<HistogramBand>& bands,
                          Palette palette = Palette::Thesis);

// A line chart: lines, shaded bands between two curves, marked points.
struct ChartLine {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
};
struct ChartBand {
  std::string name;  // e.g. "P3-P97"
  std::vector<double> x, lo, hi;
};
struct ChartPoint {
  std::string name;
  double x = 0, y = 0;
};
struct LineChart {
  std::string title;             // for screen readers; the page's caption shows it
  std::string x_label, y_label;  // carry the units: "age (months)"
  std::vector<ChartLine> lines;
  std::vector<ChartBand> bands;
  std::vector<ChartPoint> points;
  int width = 640, height = 330;  // px
};
std::string line_chart_svg(const LineChart& chart);

// ---------------------------------------------------------------------------
// The self-contained HTML report: facts, warnings, tables, plots, the
// static pictures, and the interactive 3D viewer (three.js, bundled into
// cranio at build time). Everything is inline: the page needs no other file
// and no network.

// One colour map of a viewer surface.
struct ViewerMap {
  std::string key;    // "cH", "DC_H", "signed_distance", ...
  std::string title;  // "mean curvature c(H) (thesis 3.10)"
  std::string unit;   // "mm", "1/mm", "" (dimensionless)
  MapKind kind = MapKind::Sequential;
  Eigen::VectorXd values;     // #V; NaN: not measured (grey)
  double lo = 0.0, hi = 1.0;  // the colour bar's range, in the map's unit
};
// A surface of the viewer in the head frame (+x left, +y superior,
// +z anterior), mm. Vertex colours (a scan's texture) become the map
// "texture".
struct ViewerSurface {
  std::string key;    // "a", "b"
  std::string label;  // "scan a", "atlas mean F_3-6m"
  Mesh mesh;
  std::vector<ViewerMap> maps;
  // A textured capture's photograph (Texture::image, PNG or JPEG) and the
  // (u, v) of each vertex of `mesh` (#V x 2): the colouring "as
  // photographed". Empty: none.
  std::string photo_image, photo_extension;
  Eigen::MatrixXd photo_uv;
};

struct HtmlTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};
struct HtmlFigureGroup {
  std::string caption;
  std::vector<std::filesystem::path> images;  // PNG files, embedded into the page
};
struct HtmlPlot {
  std::string caption;
  std::string svg;                    // from histogram_svg or line_chart_svg
  std::string svg_colour_blind_safe;  // the same plot in the other palette, when colours carry meaning
};
struct HtmlReport {
  std::string title;
  // Stated at the top, before any number: the frames' confidence, what
  // could not be measured and why.
  std::vector<std::pair<std::string, std::string>> warnings;
  std::vector<std::pair<std::string, std::string>> facts;  // label, value
  std::vector<HtmlTable> tables;
  std::vector<HtmlPlot> plots;
  std::vector<ViewerSurface> surfaces;  // empty: no 3D viewer
  std::vector<HtmlFigureGroup> figures;
  std::string note;  // e.g. why pictures are missing
};

// Section [report.html].
struct HtmlOptions {
  // [report.html.decimation]: surfaces larger than its target (40000
  // vertices, at least 1000) are decimated for display; the numbers are
  // not, they come from the full surfaces. Keeps an 80k-vertex comparison
  // well under 15 MB.
  DecimationOptions decimation = decimated_to(40000);
  Palette palette = Palette::Thesis;  // the page opens with it; a switch changes it
  // A capture's photograph is embedded as a JPEG at most this many pixels on
  // its longer side (a 3dMD texture is 4-8 Mpixel; 2048 keeps it near 1 MB).
  int photo_max_pixels = 2048;
  int photo_jpeg_quality = 85;
  template <class V>
  void visit(V& v) {
    v("photo_max_pixels", photo_max_pixels);
    v("photo_jpeg_quality", photo_jpeg_quality);
    v.choice("palette", palette, {{"thesis", Palette::Thesis}, {"colour_blind_safe", Palette::ColourBlindSafe}});
  }
  template <class S>
  void subsections(S& s) {
    s.section("decimation", decimation);
  }
};

// Written atomically. Text is escaped. Throws InputError for a missing
// picture, a surface whose map has the wrong length, or a display
// decimation target below 1000 vertices.
void write_html_report(const HtmlReport& report, const std::filesystem::path& path, const HtmlOptions& options = {});
// Throws InputError for options write_html_report refuses (a display
// decimation target below 1000 vertices), so that a command can refuse them
// before it writes anything.
void check_html_options(const HtmlOptions& options);

// Section [report.pdf]: report.pdf printed by headless Chromium, A4.
struct PdfOptions {
  std::string chromium = "chromium";  // executable, looked up on PATH
  double timeout_s = 120.0;
  template <class V>
  void visit(V& v) {
    v("chromium", chromium);
    v("timeout_s", timeout_s);
  }
};
// Prints `html` to `pdf` (atomically). Throws EnvironmentError when
// Chromium is missing, fails or times out.
void print_pdf(const std::filesystem::path& html, const std::filesystem::path& pdf, const PdfOptions& options = {});

// Section [report], with [report.render], [report.heatmap], [report.html]
// and [report.pdf]: how the comparison's pictures and pages are made.
struct ReportOptions {
  // z-score maps are coloured over [-z_clamp, +z_clamp]; beyond reads as the end colour.
  double z_clamp = 3.0;
  RenderOptions render;
  HeatmapOptions heatmap;
  HtmlOptions html;
  PdfOptions pdf;

  template <class V>
  void visit(V& v) {
    v("z_clamp", z_clamp);
  }
  template <class S>
  void subsections(S& s) {
    s.section("render", render);
    s.section("heatmap", heatmap);
    s.section("html", html);
    s.section("pdf", pdf);
  }
};

}  // namespace cranio
