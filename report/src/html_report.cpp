// The report as one self-contained HTML page: every picture, plot, datum and
// script is inline, so the page opens offline from anywhere (a USB stick,
// an e-mail attachment). It prints on A4 without the interactive view,
// with the static pictures instead.
#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>
#include <cranio/report.h>

#include <sstream>

#include "html_text.h"
#include "viewer_data.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;
using report_detail::html_escape;

constexpr const char* kStyle = R"css(
body{font-family:"DejaVu Sans",Arial,sans-serif;margin:1.5em auto;max-width:72em;padding:0 1em;color:#111}
h1{font-size:1.5em}h2{font-size:1.15em;margin-top:1.6em;border-bottom:1px solid #bbb}
table{border-collapse:collapse;margin:0.8em 0}td,th{border:1px solid #999;padding:0.2em 0.55em;text-align:right}
th{background:#eee}td:first-child,th:first-child{text-align:left}caption{text-align:left;font-weight:bold;padding:0.3em 0}
.warnings{border:2px solid #b35806;background:#fff4e5;padding:0.5em 1em;margin:1em 0}
.warnings li{margin:0.2em 0}
.subtitle{font-size:1.05em;margin:0.2em 0 0.8em}
table.findings{width:100%}table.findings td:first-child{text-align:left;width:44%}
table.findings td:nth-child(3){width:19%}.summary-caption{font-weight:bold;margin:0.6em 0 0}table.findings tr.outside td{background:#fde0c5}
table.findings tr.outside td:first-child{font-weight:bold}
.summary figure img{width:17em}
#viewer{border:1px solid #999;margin:1em 0}
.viewer-tools{display:flex;flex-wrap:wrap;gap:0.6em;align-items:center;padding:0.5em;background:#f4f4f4}
.viewer-canvas{width:100%;height:520px;position:relative}
.viewer-canvas canvas{display:block}
.viewer-labels{display:flex;justify-content:space-around;font-size:0.9em;padding:0.2em}
.colour-bar{padding:0.4em 0.8em}.colour-bar canvas{width:512px;height:14px;display:block;border:1px solid #777}
.bar-ends{display:flex;justify-content:space-between;width:514px;font-size:0.85em}
.viewer-status{color:#b35806;padding:0 0.5em}
figure{display:inline-block;margin:0.3em;vertical-align:top}figure img{width:15em}
figcaption{font-size:small;text-align:center}
.plot svg{max-width:100%;height:auto}@media print{.plot svg{max-width:17cm}}.plot{display:block}
.palette-cb .pal-thesis,.pal-cb{display:none}.palette-cb .pal-cb{display:inline}
@page{size:A4;margin:12mm}
@media print{.viewer-section{display:none}body{margin:0;max-width:none;font-size:10pt}h2{break-after:avoid}
table,figure,.plot{break-inside:avoid}figure img{width:5.6cm}.summary figure img{width:4.8cm}
table.findings{font-size:8.5pt}table.findings td{padding:0.1em 0.4em}.warnings{padding:0.2em 0.8em;margin:0.5em 0}
.print-break{break-before:page}}
)css";

void write_warnings(std::ostringstream& h, const HtmlReport& r) {
  if (r.warnings.empty()) return;
  h << "<div class=\"warnings\"><strong>Read first</strong><ul>\n";
  for (const auto& [k, v] : r.warnings)
    h << "<li><strong>" << html_escape(k) << ":</strong> " << html_escape(v) << "</li>\n";
  h << "</ul></div>\n";
}

void write_figure_group(std::ostringstream& h, const HtmlFigureGroup& g, const std::string& css_class) {
  h << "<div class=\"" << css_class << "\">";
  for (const fs::path& img : g.images) {
    const std::string png = read_file_bytes(img.string());
    h << "<figure><img src=\"data:image/png;base64,"
      << report_detail::base64(reinterpret_cast<const std::uint8_t*>(png.data()), png.size()) << "\" alt=\""
      << html_escape(img.stem().string()) << "\"><figcaption>" << html_escape(img.stem().string())
      << "</figcaption></figure>";
  }
  h << "</div>\n";
}

void write_findings(std::ostringstream& h, const HtmlReport& r) {
  if (r.findings.empty()) return;
  h << "<section class=\"findings-section\"><h2>Findings</h2>\n<table class=\"findings\"><tr><th>finding</th>"
       "<th>value</th><th>normal range</th><th>z</th><th>percentile</th><th>class</th></tr>\n";
  for (const HtmlFinding& f : r.findings) {
    h << "<tr" << (f.outside_normal ? " class=\"outside\"" : "") << ">";
    for (const std::string* c : {&f.sentence, &f.value, &f.normal_range, &f.z, &f.percentile, &f.severity})
      h << "<td>" << html_escape(*c) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (!r.summary.images.empty()) h << "<p class=\"summary-caption\">" << html_escape(r.summary.caption) << "</p>\n";
  write_figure_group(h, r.summary, "summary");
  h << "</section>\n";
}

void write_table(std::ostringstream& h, const HtmlTable& t) {
  h << "<table><caption>" << html_escape(t.caption) << "</caption>\n<tr>";
  for (const auto& c : t.header) h << "<th>" << html_escape(c) << "</th>";
  h << "</tr>\n";
  for (const auto& row : t.rows) {
    h << "<tr>";
    for (const auto& c : row) h << "<td>" << html_escape(c) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
}

void write_viewer(std::ostringstream& h, const HtmlReport& r, const HtmlOptions& o) {
  if (r.surfaces.empty()) return;
  h << R"(<section class="viewer-section"><h2>3D view</h2>
<div id="viewer" data-ready="false">
<div class="viewer-tools">
<label>surface <select class="mode"></select></label>
<label>colour map <select class="map"></select></label>
<label>palette <select class="palette"><option value="thesis">thesis (3.10) / blue-white-red</option>)"
       R"(<option value="colour_blind_safe">colour-blind safe (viridis / purple-orange)</option></select></label>
<span>view <button data-view="front">front</button><button data-view="back">back</button>)"
       R"(<button data-view="left">left</button><button data-view="right">right</button>)"
       R"(<button data-view="top">top</button></span>
<span>L / R: the patient's left and right. Drag to rotate, wheel to zoom, right-drag to pan.</span>
</div>
<div class="viewer-status">The 3D view needs JavaScript and WebGL; the static pictures below show the same maps.</div>
<div class="viewer-canvas"></div>
<div class="viewer-labels"></div>
<div class="colour-bar"><div class="bar-title"></div><canvas width="512" height="14"></canvas>)"
       R"(<div class="bar-ends"><span class="bar-lo"></span><span class="bar-hi"></span></div></div>
</div></section>
)";
  h << report_detail::viewer_scripts(r.surfaces, o);
}

void write_figures(std::ostringstream& h, const HtmlReport& r) {
  bool first = true;
  for (const HtmlFigureGroup& g : r.figures) {
    h << "<h2" << (first ? " class=\"print-break\"" : "") << ">" << html_escape(g.caption) << "</h2>\n";
    first = false;
    write_figure_group(h, g, "figures");
  }
}

void write_plot(std::ostringstream& h, const HtmlPlot& p) {
  h << "<h2>" << html_escape(p.caption) << "</h2>\n<div class=\"plot\">";
  if (p.svg_colour_blind_safe.empty()) {
    h << p.svg;
  } else {
    h << "<span class=\"pal-thesis\">" << p.svg << "</span><span class=\"pal-cb\">" << p.svg_colour_blind_safe
      << "</span>";
  }
  h << "</div>\n";
}

void write_methods(std::ostringstream& h, const HtmlReport& r) {
  if (r.method_tables.empty() && r.method_plots.empty()) return;
  h << "<section class=\"methods\"><h2 class=\"print-break\">Methods and measures</h2>\n";
  for (const HtmlTable& t : r.method_tables) write_table(h, t);
  for (const HtmlPlot& p : r.method_plots) write_plot(h, p);
  h << "</section>\n";
}

}  // namespace

void write_html_report(const HtmlReport& r, const fs::path& path, const HtmlOptions& o) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << html_escape(r.title)
    << "</title>\n<meta name=\"viewport\" content=\"width=device-width\">\n<style>" << kStyle
    << "</style></head>\n<body" << (o.palette == Palette::ColourBlindSafe ? " class=\"palette-cb\"" : "") << ">\n";
  h << "<h1>" << html_escape(r.title) << "</h1>\n";
  if (!r.subtitle.empty()) h << "<p class=\"subtitle\">" << html_escape(r.subtitle) << "</p>\n";
  write_warnings(h, r);
  write_findings(h, r);
  h << "<table class=\"facts" << (r.findings.empty() ? "" : " print-break") << "\">\n";
  for (const auto& [k, v] : r.facts)
    h << "<tr><th>" << html_escape(k) << "</th><td>" << html_escape(v) << "</td></tr>\n";
  h << "</table>\n";
  for (const HtmlTable& t : r.tables) write_table(h, t);
  write_viewer(h, r, o);
  for (const HtmlPlot& p : r.plots) write_plot(h, p);
  write_figures(h, r);
  write_methods(h, r);
  if (!r.note.empty()) h << "<p><em>" << html_escape(r.note) << "</em></p>\n";
  h << "</body></html>\n";
  write_text_atomically(path, h.str());
}

}  // namespace cranio
