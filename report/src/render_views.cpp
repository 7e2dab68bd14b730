// Still pictures of scalar fields on head surfaces, drawn by the report's
// own three.js viewer in headless Chromium: one page holds every job, the
// viewer draws each from every view (camera on the head frame's axes: +x
// left, +y superior, +z anterior), and the PNGs come back through the
// page's DOM. One renderer for the 3D view, the pictures and the PDF, and
// no X display.
#include <cranio/core/atomic_file.h>
#include <cranio/core/error.h>
#include <cranio/report.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "chromium.h"
#include "html_text.h"
#include "viewer_data.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;

constexpr int kMinPixels = 64;
// Hidden: laid out, the megabytes of base64 on one line took Chromium 6-7 s
// of a 12 s run (--dump-dom of ten 800 x 800 pictures); hidden, 5.5 s.
constexpr const char* kOutputOpen = "<pre id=\"cranio-stills-out\" style=\"display:none\">";

void check_request(const std::vector<RenderJob>& jobs, const RenderOptions& o) {
  static const std::vector<std::string> known{"front", "back", "left", "right", "top"};
  for (const std::string& v : o.views)
    if (std::find(known.begin(), known.end(), v) == known.end())
      throw InputError("unknown view '" + v + "'", ErrorContext("", "", "[report.render] views"),
                       "use front, back, left, right, top");
  if (o.width < kMinPixels || o.height < kMinPixels)
    throw InputError("pictures must be at least 64 x 64 pixels", ErrorContext("", "", "[report.render] width"));
  check_decimation_options(o.decimation, "[report.render.decimation]");
  if (o.decimation.target_vertices < 1000)
    throw InputError("the pictures' decimation target must be at least 1000 vertices",
                     ErrorContext("", "", "[report.render.decimation] target_vertices"));
  for (const RenderJob& j : jobs)
    if (j.values.size() != j.mesh.V.rows())
      throw InputError("picture values: " + std::to_string(j.values.size()) + " for " +
                           std::to_string(j.mesh.V.rows()) + " vertices",
                       ErrorContext("", "", "picture " + j.name));
}

ViewerSurface viewer_surface(const RenderJob& j) {
  ViewerMap m{"value", j.title, "", MapKind::Sequential, j.values, j.range_min, j.range_max};
  if (j.colours == ColourMap::Diverging) {
    const double half = std::max({std::abs(j.range_min), std::abs(j.range_max), 1e-9});
    m.kind = MapKind::Diverging;
    m.lo = -half;
    m.hi = half;
  }
  ViewerSurface s;
  s.key = j.name;
  s.label = j.name;
  s.mesh.V = j.mesh.V;
  s.mesh.F = j.mesh.F;
  s.mesh.frame = j.mesh.frame;
  s.maps.push_back(std::move(m));
  return s;
}

std::string stills_page(const std::vector<RenderJob>& jobs, const RenderOptions& o) {
  std::vector<ViewerSurface> surfaces;
  for (const RenderJob& j : jobs) surfaces.push_back(viewer_surface(j));
  HtmlOptions html;
  html.decimation = o.decimation;
  html.palette = o.palette;
  const nlohmann::json spec{{"width", o.width}, {"height", o.height}, {"views", o.views}};
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"></head><body>" << kOutputOpen << "</pre>\n"
    << "<script type=\"application/json\" id=\"cranio-stills\">" << spec.dump() << "</script>\n"
    << report_detail::viewer_scripts(surfaces, html) << "</body></html>\n";
  return h.str();
}

// "name base64" lines from the dumped DOM; the viewer writes "failed why"
// when it could not draw.
std::map<std::string, std::string> read_stills(const fs::path& dom, std::string& failure) {
  std::ifstream in(dom, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::map<std::string, std::string> out;
  const std::size_t at = text.find(kOutputOpen);
  if (at == std::string::npos) {
    failure = "Chromium returned no page";
    return out;
  }
  const std::size_t begin = at + std::string(kOutputOpen).size(), end = text.find("</pre>", begin);
  std::istringstream lines(text.substr(begin, end - begin));
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t space = line.find(' ');
    if (space == std::string::npos) continue;
    if (line.rfind("failed ", 0) == 0) {
      failure = "the viewer could not draw: " + line.substr(7);
      return {};
    }
    out[line.substr(0, space)] = report_detail::base64_decode(line.substr(space + 1));
  }
  return out;
}

}  // namespace

RenderResult render_views(const std::vector<RenderJob>& jobs, const fs::path& dir, const RenderOptions& o,
                          const ChromiumOptions& chromium) {
  check_request(jobs, o);
  RenderResult r;
  if (!o.enabled) {
    r.skipped_reason = "pictures off ([report.render] enabled = false)";
    return r;
  }
  if (jobs.empty() || o.views.empty()) return r;
  const report_detail::TempDir tmp;
  const fs::path page = tmp.path() / "stills.html", dom = tmp.path() / "dom.html";
  write_text_atomically(page, stills_page(jobs, o));
  report_detail::ChromiumRun run;
  try {
    run = report_detail::run_chromium(chromium, {"--dump-dom"}, page, dom, tmp, "run without pictures");
  } catch (const EnvironmentError& e) {
    r.skipped_reason = std::string("no pictures: ") + e.what();
    return r;
  }
  if (run.status != 0) {
    r.skipped_reason =
        run.status == -1 ? "no pictures: Chromium did not finish within [report.chromium] timeout_s"
                         : "no pictures: Chromium failed (exit " + std::to_string(run.status) + "): " + run.last_error;
    return r;
  }
  std::string failure;
  const std::map<std::string, std::string> stills = read_stills(dom, failure);
  for (const RenderJob& j : jobs)
    for (const std::string& v : o.views)
      if (failure.empty() && stills.count(j.name + "_" + v) == 0) failure = "the viewer drew no " + j.name + "_" + v;
  if (!failure.empty()) {
    r.skipped_reason = "no pictures: " + failure;
    return r;
  }
  for (const RenderJob& j : jobs)
    for (const std::string& v : o.views) {
      const fs::path file = dir / (j.name + "_" + v + ".png");
      write_text_atomically(file, stills.at(j.name + "_" + v));
      r.files.push_back(file);
    }
  r.rendered = true;
  return r;
}

}  // namespace cranio
