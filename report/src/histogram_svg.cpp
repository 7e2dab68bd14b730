// The normal histogram as an SVG heat map with its flatness bands outlined
// (thesis Figure 3.7 and Table 3.1's bands).
#include <cranio/report.h>

#include <sstream>

#include "html_text.h"

namespace cranio {

using report_detail::css_rgb;
using report_detail::html_escape;
using report_detail::svg_number;

std::string histogram_svg(const NormalHistogram& h, const std::vector<HistogramBand>& bands, Palette palette) {
  // Plot area: 2 px per degree of azimuth, 1.6 px per degree of elevation.
  constexpr double kLeft = 46, kTop = 12, kW = 720, kH = 288, kBar = 14;
  auto x_of = [&](double az) { return kLeft + (az + 180.0) / 360.0 * kW; };
  auto y_of = [&](double el) { return kTop + (90.0 - el) / 180.0 * kH; };
  const double top = h.weight.size() > 0 ? h.weight.maxCoeff() : 0.0;
  std::ostringstream s;
  const double width = kLeft + kW + 110, height = kTop + kH + 44;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"histogram\" viewBox=\"0 0 " << width << ' ' << height
    << "\" width=\"" << width << "\" height=\"" << height << "\" role=\"img\" aria-label=\"normal histogram\">";
  const double cw = kW / h.azimuth_bins, ch = kH / h.elevation_bins;
  for (int e = 0; e < h.elevation_bins; ++e)
    for (int a = 0; a < h.azimuth_bins; ++a) {
      const double t = top > 0 ? h.weight(e, a) / top : 0.0;
      s << "<rect class=\"bin\" x=\"" << svg_number(kLeft + a * cw) << "\" y=\""
        << svg_number(kTop + (h.elevation_bins - 1 - e) * ch) << "\" width=\"" << svg_number(cw) << "\" height=\""
        << svg_number(ch) << "\" fill=\"" << css_rgb(palette_colour(palette, MapKind::Sequential, t))
        << "\"><title>azimuth " << svg_number(-180.0 + (a + 0.5) * 360.0 / h.azimuth_bins, 3) << " deg, elevation "
        << svg_number(-90.0 + (e + 0.5) * 180.0 / h.elevation_bins, 3) << " deg: " << svg_number(h.weight(e, a))
        << "</title></rect>";
    }
  for (const HistogramBand& b : bands) {
    const double x0 = x_of(b.az_min), x1 = x_of(b.az_max), y0 = y_of(b.el_max), y1 = y_of(b.el_min);
    s << "<rect class=\"band\" x=\"" << svg_number(x0) << "\" y=\"" << svg_number(y0) << "\" width=\""
      << svg_number(x1 - x0) << "\" height=\"" << svg_number(y1 - y0)
      << "\" fill=\"none\" stroke=\"#fff\" stroke-width=\"3\"/><rect x=\"" << svg_number(x0) << "\" y=\""
      << svg_number(y0) << "\" width=\"" << svg_number(x1 - x0) << "\" height=\"" << svg_number(y1 - y0)
      << "\" fill=\"none\" stroke=\"#000\" stroke-width=\"1.2\" stroke-dasharray=\"5 3\"/>";
    s << "<text x=\"" << svg_number((x0 + x1) / 2) << "\" y=\"" << svg_number(y0 + 14)
      << "\" text-anchor=\"middle\" font-size=\"12\" font-weight=\"bold\" fill=\"#fff\" stroke=\"#000\" "
         "stroke-width=\"0.6\">"
      << html_escape(b.label) << "</text>";
  }
  // Axes: degrees, in the thesis frame.
  for (int az = -180; az <= 180; az += 60)
    s << "<text x=\"" << svg_number(x_of(az)) << "\" y=\"" << kTop + kH + 14
      << "\" text-anchor=\"middle\" font-size=\"11\">" << az << "</text>";
  for (int el = -90; el <= 90; el += 45)
    s << "<text x=\"" << kLeft - 4 << "\" y=\"" << svg_number(y_of(el) + 4)
      << "\" text-anchor=\"end\" font-size=\"11\">" << el << "</text>";
  s << "<text x=\"" << kLeft + kW / 2 << "\" y=\"" << kTop + kH + 32
    << "\" text-anchor=\"middle\" font-size=\"12\">azimuth (degrees, thesis frame)</text>";
  s << "<text transform=\"translate(12 " << kTop + kH / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"12\">elevation (degrees; negative: superior)</text>";
  // Colour bar: bin weight over the largest bin's.
  const double bx = kLeft + kW + 16;
  for (int i = 0; i < 32; ++i)
    s << "<rect x=\"" << bx << "\" y=\"" << svg_number(kTop + kH - (i + 1) * kH / 32) << "\" width=\"" << kBar
      << "\" height=\"" << svg_number(kH / 32 + 0.5) << "\" fill=\""
      << css_rgb(palette_colour(palette, MapKind::Sequential, (i + 0.5) / 32)) << "\"/>";
  s << "<text x=\"" << bx + kBar + 3 << "\" y=\"" << kTop + 10 << "\" font-size=\"11\">max</text><text x=\""
    << bx + kBar + 3 << "\" y=\"" << kTop + kH << "\" font-size=\"11\">0</text><text x=\"" << bx << "\" y=\""
    << kTop + kH + 32 << "\" font-size=\"11\">weight / max</text></svg>";
  return s.str();
}

}  // namespace cranio
