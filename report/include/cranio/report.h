// The report stage: pictures and pages of comparison results. Images are
// PNG (8-bit RGB). Surfaces are drawn by the report's own three.js viewer in
// headless Chromium, which needs no X display.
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

// Section [report.chromium]: headless Chromium, which draws the still
// pictures (with the report's own viewer) and prints the PDF. It needs no X
// display.
struct ChromiumOptions {
  std::string executable = "chromium";  // looked up on PATH
  double timeout_s = 120.0;             // per run: one for all pictures of a command, one per PDF
  template <class V>
  void visit(V& v) {
    v("executable", executable);
    v("timeout_s", timeout_s);
  }
};

// Section [report.render]: the still pictures.
struct RenderOptions {
  bool enabled = true;  // false: no pictures (batch runs that read only the numbers; one Chromium run less)
  int width = 800;      // pixels, colour bar included (its fifth on the right)
  int height = 800;
  // Any of front, back, left, right, top (head frame: +x left, +y superior, +z anterior).
  std::vector<std::string> views{"front", "back", "left", "right", "top"};
  Palette palette = Palette::Thesis;  // from [report.html] palette
  // [report.render.decimation]: surfaces are drawn decimated to this
  // many vertices (at least 1000), as in the 3D view; 40000 vertices look
  // the same at 800 px.
  DecimationOptions decimation = decimated_to(40000);

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("width", width);
    v("height", height);
  }
  template <class S>
  void subsections(S& s) {
    s.section("decimation", decimation);
  }
};

enum class ColourMap {
  ThesisFalseColour,  // sequential, formula 3.10 over [0, 1] (curvature maps, DC maps)
  Diverging,          // blue - white - red, symmetric about 0 (signed distance, z-scores)
};

// One set of pictures: a surface in the head frame (mm) coloured by
// per-vertex values (NaN: not measured, grey), seen from every view.
struct RenderJob {
  std::string name;  // the files are <dir>/<name>_<view>.png
  Mesh mesh;
  Eigen::VectorXd values;  // #V
  ColourMap colours = ColourMap::ThesisFalseColour;
  double range_min = 0.0;  // value shown by the first colour; Diverging uses -max(|min|, |max|) .. +
  double range_max = 1.0;
  std::string title;  // the colour bar's title, units included: "c(H)", "signed distance (mm)"
};

struct RenderResult {
  std::vector<std::filesystem::path> files;  // one PNG per job and view, in order
  bool rendered = false;
  std::string skipped_reason;  // why nothing was drawn (Chromium missing or failing)
};

// Draws every job from every view with the L / R marks and a colour bar,
// in one headless Chromium run through the report's three.js viewer (no X
// display needed). When Chromium is missing or fails nothing is written
// and skipped_reason says why: pictures are optional, numbers are not.
// Throws InputError for an unknown view, a size below 64 px, values of the
// wrong length or a decimation target below 1000 vertices.
RenderResult render_views(const std::vector<RenderJob>& jobs, const std::filesystem::path& dir,
                          const RenderOptions& options = {}, const ChromiumOptions& chromium = {});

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
// A line of the findings block, as printed.
struct HtmlFinding {
  std::string sentence;  // "Right posterior flattening, moderate: CVAI 7.4 % (CHOA level 3) ..."
  std::string value, normal_range, z, percentile, severity;
  bool outside_normal = false;  // highlighted
};
struct HtmlReport {
  std::string title;
  std::string subtitle;  // who is measured against what: "girl, 5 months; against atlas F_3-6m (12 members)"
  // Stated at the top, before any number: the frames' confidence, what
  // could not be measured and why.
  std::vector<std::pair<std::string, std::string>> warnings;
  // The first page, which stands alone when printed: the findings, then
  // these pictures. Empty: no findings block (the atlas pages).
  std::vector<HtmlFinding> findings;
  HtmlFigureGroup summary;
  std::vector<std::pair<std::string, std::string>> facts;  // label, value
  std::vector<HtmlTable> tables;
  std::vector<HtmlPlot> plots;
  std::vector<ViewerSurface> surfaces;  // empty: no 3D viewer
  std::vector<HtmlFigureGroup> figures;
  // "Methods and measures", last: the thesis's measures with their formula
  // references.
  std::vector<HtmlTable> method_tables;
  std::vector<HtmlPlot> method_plots;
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

// Prints `html` to `pdf` (A4, atomically). Throws EnvironmentError when
// Chromium is missing, fails or times out.
void print_pdf(const std::filesystem::path& html, const std::filesystem::path& pdf,
               const ChromiumOptions& options = {});

// Section [report], with [report.render], [report.heatmap], [report.html]
// and [report.chromium]: how the comparison's pictures and pages are made.
struct ReportOptions {
  // z-score maps are coloured over [-z_clamp, +z_clamp]; beyond reads as the end colour.
  double z_clamp = 3.0;
  RenderOptions render;
  HeatmapOptions heatmap;
  HtmlOptions html;
  ChromiumOptions chromium;

  template <class V>
  void visit(V& v) {
    v("z_clamp", z_clamp);
  }
  template <class S>
  void subsections(S& s) {
    s.section("render", render);
    s.section("heatmap", heatmap);
    s.section("html", html);
    s.section("chromium", chromium);
  }
};

}  // namespace cranio
