// A small line chart as SVG: axes with rounded ticks, lines, shaded bands
// and labelled points. Line colours are Okabe & Ito's (colour-blind safe).
#include <cranio/report.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "html_text.h"

namespace cranio {
namespace {

using report_detail::html_escape;
using report_detail::svg_number;

constexpr const char* kLineColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000"};
constexpr int kTicks = 5;

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // Widened to round ticks; a flat or empty range gets a unit span.
  [[nodiscard]] double step() const {
    const double span = hi - lo;
    const double raw = span / kTicks;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
      if (raw <= m * mag) return m * mag;
    return 10.0 * mag;
  }
  void round() {
    if (!(lo <= hi)) lo = 0, hi = 1;
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) lo -= 0.5, hi += 0.5;
    const double st = step();
    lo = std::floor(lo / st) * st;
    hi = std::ceil(hi / st) * st;
  }
};

}  // namespace

std::string line_chart_svg(const LineChart& c) {
  Range xr, yr;
  for (const ChartLine& l : c.lines) {
    for (double x : l.x) xr.add(x);
    for (double y : l.y) yr.add(y);
  }
  for (const ChartBand& b : c.bands) {
    for (double x : b.x) xr.add(x);
    for (double y : b.lo) yr.add(y);
    for (double y : b.hi) yr.add(y);
  }
  for (const ChartPoint& p : c.points) xr.add(p.x), yr.add(p.y);
  xr.round();
  yr.round();
  const double left = 64, top = 12, right = 170, bottom = 44;
  const double w = c.width - left - right, h = c.height - top - bottom;
  auto X = [&](double x) { return svg_number(left + (x - xr.lo) / (xr.hi - xr.lo) * w); };
  auto Y = [&](double y) { return svg_number(top + (yr.hi - y) / (yr.hi - yr.lo) * h); };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" viewBox=\"0 0 " << c.width << ' ' << c.height
    << "\" width=\"" << c.width << "\" height=\"" << c.height << "\" role=\"img\" aria-label=\"" << html_escape(c.title)
    << "\">";
  // Grid and ticks.
  for (double x = xr.lo, st = xr.step(); x <= xr.hi + st / 2; x += st)
    s << "<line x1=\"" << X(x) << "\" x2=\"" << X(x) << "\" y1=\"" << top << "\" y2=\"" << top + h
      << "\" stroke=\"#ddd\"/><text x=\"" << X(x) << "\" y=\"" << top + h + 14
      << "\" text-anchor=\"middle\" font-size=\"11\">" << svg_number(x, 4) << "</text>";
  for (double y = yr.lo, st = yr.step(); y <= yr.hi + st / 2; y += st)
    s << "<line x1=\"" << left << "\" x2=\"" << left + w << "\" y1=\"" << Y(y) << "\" y2=\"" << Y(y)
      << "\" stroke=\"#ddd\"/><text x=\"" << left - 4 << "\" y=\"" << Y(y)
      << "\" dy=\"4\" text-anchor=\"end\" font-size=\"11\">" << svg_number(y, 4) << "</text>";
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << w << "\" height=\"" << h
    << "\" fill=\"none\" stroke=\"#555\"/>";
  s << "<text x=\"" << left + w / 2 << "\" y=\"" << c.height - 8 << "\" text-anchor=\"middle\" font-size=\"12\">"
    << html_escape(c.x_label) << "</text><text transform=\"translate(14 " << top + h / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">" << html_escape(c.y_label) << "</text>";
  double legend_y = top + 8;
  auto legend = [&](const std::string& swatch, const std::string& name) {
    s << swatch << "<text x=\"" << left + w + 30 << "\" y=\"" << legend_y + 4 << "\" font-size=\"11\">"
      << html_escape(name) << "</text>";
    legend_y += 16;
  };
  for (std::size_t i = 0; i < c.bands.size(); ++i) {
    const ChartBand& b = c.bands[i];
    std::string d;
    for (std::size_t k = 0; k < b.x.size(); ++k) d += (k ? " L" : "M") + X(b.x[k]) + ' ' + Y(b.hi[k]);
    for (std::size_t k = b.x.size(); k-- > 0;) d += " L" + X(b.x[k]) + ' ' + Y(b.lo[k]);
    const std::string opacity = svg_number(0.14 + 0.12 * static_cast<double>(i));
    s << "<path class=\"band\" d=\"" << d << " Z\" fill=\"#0072B2\" fill-opacity=\"" << opacity
      << "\" stroke=\"none\"/>";
    legend("<rect x=\"" + svg_number(left + w + 8) + "\" y=\"" + svg_number(legend_y - 4) +
               "\" width=\"16\" height=\"9\" fill=\"#0072B2\" fill-opacity=\"" + opacity + "\"/>",
           b.name);
  }
  for (std::size_t i = 0; i < c.lines.size(); ++i) {
    const ChartLine& l = c.lines[i];
    const char* colour = kLineColours[i % std::size(kLineColours)];
    std::string d;
    for (std::size_t k = 0; k < l.x.size() && k < l.y.size(); ++k)
      if (std::isfinite(l.y[k])) d += (d.empty() ? "M" : " L") + X(l.x[k]) + ' ' + Y(l.y[k]);
    const std::string dash = l.dashed ? "\" stroke-dasharray=\"6 3" : "";
    s << "<path class=\"line\" d=\"" << d << "\" fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2" << dash
      << "\"/>";
    for (std::size_t k = 0; k < l.x.size() && k < l.y.size() && l.x.size() <= 40; ++k)
      if (std::isfinite(l.y[k]))
        s << "<circle cx=\"" << X(l.x[k]) << "\" cy=\"" << Y(l.y[k]) << "\" r=\"2.5\" fill=\"" << colour << "\"/>";
    legend("<line x1=\"" + svg_number(left + w + 8) + "\" x2=\"" + svg_number(left + w + 24) + "\" y1=\"" +
               svg_number(legend_y) + "\" y2=\"" + svg_number(legend_y) + "\" stroke=\"" + colour +
               "\" stroke-width=\"2" + dash + "\"/>",
           l.name);
  }
  for (const ChartPoint& p : c.points) {
    s << "<circle class=\"point\" cx=\"" << X(p.x) << "\" cy=\"" << Y(p.y)
      << "\" r=\"5\" fill=\"#D55E00\" stroke=\"#000\"/><text x=\"" << X(p.x) << "\" y=\"" << Y(p.y)
      << "\" dx=\"8\" dy=\"-6\" font-size=\"11\">" << html_escape(p.name) << "</text>";
  }
  s << "</svg>";
  return s.str();
}

}  // namespace cranio
