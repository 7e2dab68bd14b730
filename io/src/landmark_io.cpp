// Landmark readers. Text formats are parsed here; labelled VTK point sets go
// through the VTK reader of vtk_io.cpp.
#include <cranio/core/error.h>
#include <cranio/io/landmark_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io_common.h"

namespace cranio {
namespace fs = std::filesystem;
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\"");
  const auto e = s.find_last_not_of(" \t\"");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split_commas(std::string_view line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trim(cur));
  return out;
}

double number(const std::string& text, const fs::path& path, const std::string& where) {
  double v = 0.0;
  if (!io::parse_double(text, v) || !std::isfinite(v))
    io::fail(path, where, "'" + text + "' is not a finite coordinate");
  return v;
}

// A text field of a markups object: absent is empty, a whole number is its
// digits (older files store coordinateSystem as 0 or 1), anything else is
// refused (nlohmann's type error escaped here: found by fuzz_landmarks).
std::string text_field(const nlohmann::json& o, const char* key, const fs::path& path, const std::string& where) {
  if (!o.contains(key)) return {};
  const nlohmann::json& v = o[key];
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  io::fail(path, where, std::string("\"") + key + "\" is not text");
}

// 3D Slicer markups: {"markups": [{"coordinateSystem": "LPS",
// "controlPoints": [{"label": ..., "position": [x, y, z]}]}]}.
LandmarkSet read_markups_json(const fs::path& path, const std::string& text) {
  LandmarkSet out;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    io::fail(path, "byte " + std::to_string(e.byte), "not valid JSON");
  } catch (const nlohmann::json::exception& e) {
    // Valid syntax the parser still refuses (a number out of range, nesting
    // too deep): found by fuzz_landmarks, which saw it escape.
    io::fail(path, "JSON", std::string("cannot be read (") + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("markups") || !j["markups"].is_array())
    io::fail(path, "markups", "no \"markups\" list: not a 3D Slicer markups file");
  for (const auto& m : j["markups"]) {
    if (!m.is_object()) io::fail(path, "markups", "a markup is not an object");
    const std::string cs = text_field(m, "coordinateSystem", path, "markups");
    if (!cs.empty()) out.coordinate_system = cs == "0" ? "RAS" : cs == "1" ? "LPS" : cs;
    if (!m.contains("controlPoints")) continue;
    std::size_t k = 0;
    for (const auto& p : m["controlPoints"]) {
      const std::string where = "controlPoints[" + std::to_string(k++) + "]";
      if (!p.is_object() || !p.contains("position") || !p["position"].is_array() || p["position"].size() != 3)
        io::fail(path, where, "a control point without a 3-number position");
      Landmark l;
      l.name = text_field(p, "label", path, where);
      for (int c = 0; c < 3; ++c) {
        if (!p["position"][static_cast<std::size_t>(c)].is_number()) io::fail(path, where, "position is not numeric");
        l.position[c] = p["position"][static_cast<std::size_t>(c)].get<double>();
        if (!std::isfinite(l.position[c])) io::fail(path, where, "non-finite position");
      }
      out.points.push_back(l);
    }
  }
  return out;
}

// .fcsv ("# CoordinateSystem = LPS", "# columns = id,x,y,z,...,label,...")
// and plain CSV (name,x,y,z with an optional header line).
LandmarkSet read_csv_like(const fs::path& path, const std::string& text, bool fcsv) {
  LandmarkSet out;
  int ix = 1, iy = ix + 1, iz = ix + 2, iname = fcsv ? 11 : 0;
  io::LineReader lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const std::string where = "line " + std::to_string(lines.line_number());
    std::string l = trim(std::string(line));
    if (l.empty()) continue;
    if (l[0] == '#') {
      const std::string low = lower(l);
      if (const auto p = low.find("coordinatesystem"); p != std::string::npos) {
        const std::string v = trim(l.substr(l.find('=') == std::string::npos ? l.size() : l.find('=') + 1));
        out.coordinate_system = v == "0" ? "RAS" : v == "1" ? "LPS" : v == "2" ? "IJK" : v;
      }
      if (const auto p = low.find("columns"); p != std::string::npos && low.find('=') != std::string::npos) {
        const auto cols = split_commas(low.substr(low.find('=') + 1));
        for (std::size_t c = 0; c < cols.size(); ++c) {
          if (cols[c] == "x") ix = static_cast<int>(c);
          if (cols[c] == "y") iy = static_cast<int>(c);
          if (cols[c] == "z") iz = static_cast<int>(c);
          if (cols[c] == "label") iname = static_cast<int>(c);
        }
      }
      continue;
    }
    const auto cells = split_commas(l);
    const auto need = static_cast<std::size_t>(std::max({ix, iy, iz, iname}) + 1);
    if (cells.size() < need)
      io::fail(path, where, "expected " + std::to_string(need) + " comma-separated fields",
               fcsv ? "" : "write one landmark per line as name,x,y,z");
    double probe = 0.0;
    if (!fcsv && out.points.empty() && !io::parse_double(cells[static_cast<std::size_t>(ix)], probe)) {
      // A header line: take the columns from it.
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::string h = lower(cells[c]);
        if (h == "x") ix = static_cast<int>(c);
        if (h == "y") iy = static_cast<int>(c);
        if (h == "z") iz = static_cast<int>(c);
        if (h == "name" || h == "label") iname = static_cast<int>(c);
      }
      continue;
    }
    Landmark lm;
    lm.name = cells[static_cast<std::size_t>(iname)];
    lm.position = {number(cells[static_cast<std::size_t>(ix)], path, where),
                   number(cells[static_cast<std::size_t>(iy)], path, where),
                   number(cells[static_cast<std::size_t>(iz)], path, where)};
    out.points.push_back(lm);
  }
  return out;
}

}  // namespace

LandmarkSet read_landmarks(const fs::path& path) {
  const std::string file = lower(path.filename().string());
  auto ends = [&](const std::string& s) { return file.size() >= s.size() && file.ends_with(s); };
  LandmarkSet out;
  if (ends(".vtp") || ends(".vtk")) {
    std::vector<std::string> names;
    const MatrixX3d P = io::read_vtk_labelled_points(path, names);
    if (names.empty() && P.rows() > 0)
      io::fail(path, "point data", "the points have no names",
               "landmark files need a string array of names (LandmarkName), or use .mrk.json/.fcsv/.csv");
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      if (!P.row(i).allFinite()) io::fail(path, "point " + std::to_string(i), "non-finite position");
      out.points.push_back({names[static_cast<std::size_t>(i)], P.row(i).transpose()});
    }
  } else {
    const std::string text = io::read_bytes(path);
    if (ends(".json"))
      out = read_markups_json(path, text);
    else if (ends(".fcsv"))
      out = read_csv_like(path, text, true);
    else if (ends(".csv") || ends(".txt"))
      out = read_csv_like(path, text, false);
    else
      io::fail(path, "extension", "unknown landmark format", "use .mrk.json, .fcsv, .csv (name,x,y,z) or .vtp");
  }
  // A trailing empty name is how VTK string arrays often end; unnamed
  // points cannot be used by name.
  std::erase_if(out.points, [](const Landmark& l) { return normalised_landmark_name(l.name).empty(); });
  if (out.points.empty()) io::fail(path, {}, "no named landmarks in the file");
  return out;
}

}  // namespace cranio
