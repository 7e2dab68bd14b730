// Surfaces for the 3D viewer: decimated by [report.html.decimation]
// (maps and colours follow the kept vertices), positions float32, faces
// uint32, each map quantised to uint16 over its colour-bar range (65535:
// not measured). Little-endian, base64: about 30 bytes per vertex with
// five maps.
#include <cranio/core/error.h>
#include <cranio/surface.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "html_text.h"
#include "photo_image.h"
#include "viewer_data.h"

namespace cranio::report_detail {

extern const char kViewerScript[];  // the bundled viewer (viewer_script.cpp, generated)

namespace {

constexpr int kPaletteSize = 256;
constexpr std::uint16_t kNotMeasured = 65535;
constexpr double kTopCode = 65534.0;

template <class T>
std::string encode(const std::vector<T>& v) {
  return base64(reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(T));
}

std::string palette_hex(Palette palette, MapKind kind) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (int i = 0; i < kPaletteSize; ++i) {
    const Eigen::Vector3d c = palette_colour(palette, kind, i / (kPaletteSize - 1.0));
    for (int k = 0; k < 3; ++k) {
      const int b = static_cast<int>(std::lround(255.0 * std::clamp(c[k], 0.0, 1.0)));
      out += kHex[b >> 4];
      out += kHex[b & 15];
    }
  }
  return out;
}

std::string array_name(std::size_t i) {
  return "viewer_map_" + std::to_string(i);
}

constexpr const char* kPhotoUv = "viewer_photo_uv";

bool has_photo(const ViewerSurface& s) {
  return !s.photo_image.empty() && s.photo_uv.rows() == s.mesh.V.rows() && s.photo_uv.cols() == 2;
}

// The surface with its maps as arrays, decimated when it is too large.
Mesh display_mesh(const ViewerSurface& s, const HtmlOptions& o) {
  Mesh m;
  m.V = s.mesh.V;
  m.F = s.mesh.F;
  m.colors = s.mesh.colors;
  m.frame = s.mesh.frame;
  for (std::size_t i = 0; i < s.maps.size(); ++i) {
    if (s.maps[i].values.size() != s.mesh.V.rows())
      throw InputError("map '" + s.maps[i].key + "' has " + std::to_string(s.maps[i].values.size()) + " values for " +
                           std::to_string(s.mesh.V.rows()) + " vertices",
                       ErrorContext("", "", "surface " + s.key));
    m.arrays[array_name(i)] = s.maps[i].values;
  }
  if (has_photo(s)) m.arrays[kPhotoUv] = s.photo_uv;
  try {
    return decimate_mesh(m, o.decimation);
  } catch (const Error&) {
    // A surface the decimation cannot take is shown whole: a larger page
    // rather than none.
    return m;
  }
}

nlohmann::json surface_json(const ViewerSurface& s, const HtmlOptions& o) {
  const Mesh m = display_mesh(s, o);
  std::vector<float> positions(static_cast<std::size_t>(3 * m.V.rows()));
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    for (int k = 0; k < 3; ++k) positions[static_cast<std::size_t>(3 * v + k)] = static_cast<float>(m.V(v, k));
  std::vector<std::uint32_t> faces(static_cast<std::size_t>(3 * m.F.rows()));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) faces[static_cast<std::size_t>(3 * f + k)] = static_cast<std::uint32_t>(m.F(f, k));
  nlohmann::json j{{"key", s.key},
                   {"label", s.label},
                   {"vertices", m.V.rows()},
                   {"full_vertices", s.mesh.V.rows()},
                   {"positions", encode(positions)},
                   {"faces", encode(faces)},
                   {"maps", nlohmann::json::array()}};
  for (std::size_t i = 0; i < s.maps.size(); ++i) {
    const ViewerMap& mp = s.maps[i];
    const Eigen::VectorXd& values = m.arrays.at(array_name(i));
    const double span = mp.hi > mp.lo ? mp.hi - mp.lo : 1.0;
    std::vector<std::uint16_t> codes(static_cast<std::size_t>(values.size()));
    for (Eigen::Index v = 0; v < values.size(); ++v)
      codes[static_cast<std::size_t>(v)] =
          std::isfinite(values(v))
              ? static_cast<std::uint16_t>(std::lround(std::clamp((values(v) - mp.lo) / span, 0.0, 1.0) * kTopCode))
              : kNotMeasured;
    j["maps"].push_back({{"key", mp.key},
                         {"title", mp.title},
                         {"unit", mp.unit},
                         {"kind", mp.kind == MapKind::Sequential ? "sequential" : "diverging"},
                         {"lo", mp.lo},
                         {"hi", mp.hi},
                         {"values", encode(codes)}});
  }
  if (has_photo(s) && m.arrays.count(kPhotoUv) > 0) {
    const std::string uri = photo_data_uri(s.photo_image, s.photo_extension, o.photo_max_pixels, o.photo_jpeg_quality);
    const Eigen::MatrixXd& uv = m.arrays.at(kPhotoUv);
    std::vector<float> flat(static_cast<std::size_t>(2 * m.V.rows()));
    for (Eigen::Index v = 0; v < m.V.rows(); ++v)
      for (int k = 0; k < 2; ++k)
        flat[static_cast<std::size_t>(2 * v + k)] = std::isfinite(uv(v, k)) ? static_cast<float>(uv(v, k)) : 0.0f;
    if (!uri.empty()) j["photo"] = {{"uv", encode(flat)}, {"image", uri}};
  }
  if (m.has_colors()) {
    std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3 * m.V.rows()));
    for (Eigen::Index v = 0; v < m.V.rows(); ++v)
      for (int k = 0; k < 3; ++k) rgb[static_cast<std::size_t>(3 * v + k)] = m.colors(v, k);
    j["texture"] = encode(rgb);
  }
  return j;
}

}  // namespace

nlohmann::json viewer_data(const std::vector<ViewerSurface>& surfaces, const HtmlOptions& o) {
  check_html_options(o);
  nlohmann::json j;
  j["palette"] = o.palette == Palette::Thesis ? "thesis" : "colour_blind_safe";
  for (const auto& [name, p] : {std::pair{"thesis", Palette::Thesis}, {"colour_blind_safe", Palette::ColourBlindSafe}})
    j["palettes"][name] = {{"sequential", palette_hex(p, MapKind::Sequential)},
                           {"diverging", palette_hex(p, MapKind::Diverging)}};
  j["surfaces"] = nlohmann::json::array();
  for (const ViewerSurface& s : surfaces) j["surfaces"].push_back(surface_json(s, o));
  j["default_map"] = surfaces.empty() || surfaces.front().maps.empty() ? "" : surfaces.front().maps.front().key;
  j["side_by_side"] = surfaces.size() > 1;
  return j;
}

std::string viewer_scripts(const std::vector<ViewerSurface>& surfaces, const HtmlOptions& o) {
  std::string data = viewer_data(surfaces, o).dump();
  // JSON reads \u003c as "<".
  for (std::size_t at = data.find('<'); at != std::string::npos; at = data.find('<', at))
    data.replace(at, 1, "\\u003c");
  return "<script type=\"application/json\" id=\"cranio-data\">" + data + "</script>\n<script>" + kViewerScript +
         "</script>\n";
}

}  // namespace cranio::report_detail

namespace cranio {

void check_html_options(const HtmlOptions& o) {
  check_decimation_options(o.decimation, "[report.html.decimation]");
  if (o.decimation.target_vertices < 1000)
    throw InputError("the display decimation's target must be at least 1000 vertices",
                     ErrorContext("", "", "[report.html.decimation] target_vertices"));
}

}  // namespace cranio
