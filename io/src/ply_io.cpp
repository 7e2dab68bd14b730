// PLY (Turk 1994): ASCII and binary, any element layout. Extra vertex
// properties become per-vertex arrays; red/green/blue become colors.
#include <bit>
#include <cmath>
#include <cstring>

#include "io_common.h"

namespace cranio::io {
namespace fs = std::filesystem;
namespace {

enum class Type { I8, U8, I16, U16, I32, U32, F32, F64 };

int type_size(Type t) {
  switch (t) {
    case Type::I8:
    case Type::U8:
      return 1;
    case Type::I16:
    case Type::U16:
      return 2;
    case Type::I32:
    case Type::U32:
    case Type::F32:
      return 4;
    case Type::F64:
      return 8;
  }
  return 0;
}

bool parse_type(std::string_view s, Type& t) {
  if (s == "char" || s == "int8")
    t = Type::I8;
  else if (s == "uchar" || s == "uint8")
    t = Type::U8;
  else if (s == "short" || s == "int16")
    t = Type::I16;
  else if (s == "ushort" || s == "uint16")
    t = Type::U16;
  else if (s == "int" || s == "int32")
    t = Type::I32;
  else if (s == "uint" || s == "uint32")
    t = Type::U32;
  else if (s == "float" || s == "float32")
    t = Type::F32;
  else if (s == "double" || s == "float64")
    t = Type::F64;
  else
    return false;
  return true;
}

struct Property {
  std::string name;
  Type type = Type::F32;
  bool is_list = false;
  Type count_type = Type::U8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

// Reads binary scalars with bounds checks; `swap` for big-endian files.
class BinaryCursor {
 public:
  BinaryCursor(std::string_view data, bool swap, const fs::path& path) : data_(data), swap_(swap), path_(path) {}
  double read(Type t, const char* element, std::size_t index) {
    const auto n = static_cast<std::size_t>(type_size(t));
    if (pos_ + n > data_.size())
      fail(path_, std::string(element) + " " + std::to_string(index), "file is truncated",
           "the file ended early; re-export or copy it again");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (swap_)
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case Type::I8:
        return static_cast<double>(static_cast<std::int8_t>(b[0]));
      case Type::U8:
        return static_cast<double>(b[0]);
      case Type::I16: {
        std::int16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::U16: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return v;
      }
      case Type::I32: {
        std::int32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::U32: {
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return v;
      }
      case Type::F32: {
        float v;
        std::memcpy(&v, b, 4);
        return static_cast<double>(v);
      }
      case Type::F64: {
        double v;
        std::memcpy(&v, b, 8);
        return v;
      }
    }
    return 0.0;
  }
  [[nodiscard]] bool at_end() const { return pos_ >= data_.size(); }

 private:
  std::string_view data_;
  bool swap_;
  const fs::path& path_;
  std::size_t pos_ = 0;
};

class AsciiCursor {
 public:
  AsciiCursor(std::string_view data, const fs::path& path) : tokens_(data), path_(path) {}
  double read(Type, const char* element, std::size_t index) {
    const auto where = [&] { return std::string(element) + " " + std::to_string(index); };
    std::string_view tok;
    if (!tokens_.next(tok)) fail(path_, where(), "file is truncated", "the file ended early; re-export it");
    double v = 0.0;
    if (!parse_double(tok, v)) fail(path_, where(), "cannot parse number '" + std::string(tok) + "'");
    return v;
  }

 private:
  Tokens tokens_;
  const fs::path& path_;
};

// Where each vertex property goes.
enum class Slot { X, Y, Z, Red, Green, Blue, Array, Skip };

struct VertexLayout {
  std::vector<Slot> slots;  // one per property
  std::vector<std::string> array_names;
  bool has_color = false;
  bool color_is_float = false;  // colours in [0, 1] rather than 0..255
};

VertexLayout vertex_layout(const Element& el, const fs::path& path) {
  VertexLayout l;
  for (const Property& p : el.properties) {
    const std::string& n = p.name;
    Slot s = Slot::Array;
    if (p.is_list)
      s = Slot::Skip;
    else if (n == "x")
      s = Slot::X;
    else if (n == "y")
      s = Slot::Y;
    else if (n == "z")
      s = Slot::Z;
    else if (n == "red" || n == "r" || n == "diffuse_red")
      s = Slot::Red;
    else if (n == "green" || n == "g" || n == "diffuse_green")
      s = Slot::Green;
    else if (n == "blue" || n == "b" || n == "diffuse_blue")
      s = Slot::Blue;
    else if (n == "alpha" || n == "a" || n == "diffuse_alpha")
      s = Slot::Skip;
    if (s == Slot::Red || s == Slot::Green || s == Slot::Blue)
      l.color_is_float = p.type == Type::F32 || p.type == Type::F64;
    if (s == Slot::Array) l.array_names.push_back(n);
    l.slots.push_back(s);
  }
  auto has = [&](Slot s) { return std::count(l.slots.begin(), l.slots.end(), s) > 0; };
  if (!(has(Slot::X) && has(Slot::Y) && has(Slot::Z)))
    fail(path, "header", "vertex element lacks x, y or z properties");
  l.has_color = has(Slot::Red);
  return l;
}

// A list's length as the file gives it: a whole number up to 1e6 (how many
// values follow); a negative, fractional or NaN count is a damaged file.
std::size_t list_length(double count, const fs::path& path, const std::string& where) {
  if (!(count >= 0.0 && count <= 1e6) || count != std::floor(count))
    fail(path, where, "implausible list length", "the file is damaged; re-export it");
  return static_cast<std::size_t>(count);
}

template <class Cursor>
void read_vertices(Cursor& cur, const Element& el, const fs::path& path, Mesh& mesh) {
  const VertexLayout l = vertex_layout(el, path);
  const auto nv = static_cast<Eigen::Index>(el.count);
  std::vector<double> xyz(3 * el.count);
  if (l.has_color) mesh.colors.resize(nv, 3);
  std::vector<Eigen::MatrixXd*> arrays;
  for (const auto& name : l.array_names) {
    auto& a = mesh.arrays[name];
    a.resize(nv, 1);
    arrays.push_back(&a);
  }
  for (std::size_t i = 0; i < el.count; ++i) {
    std::size_t array_k = 0;
    for (std::size_t k = 0; k < el.properties.size(); ++k) {
      const Property& p = el.properties[k];
      if (p.is_list) {
        const std::size_t n = list_length(cur.read(p.count_type, "vertex", i), path, "vertex " + std::to_string(i));
        for (std::size_t j = 0; j < n; ++j) cur.read(p.type, "vertex", i);
        continue;
      }
      const double v = cur.read(p.type, "vertex", i);
      switch (l.slots[k]) {
        case Slot::X:
        case Slot::Y:
        case Slot::Z:
          xyz[3 * i + static_cast<std::size_t>(l.slots[k] == Slot::X ? 0 : l.slots[k] == Slot::Y ? 1 : 2)] = v;
          break;
        case Slot::Red:
        case Slot::Green:
        case Slot::Blue: {
          const int c = l.slots[k] == Slot::Red ? 0 : l.slots[k] == Slot::Green ? 1 : 2;
          const double scaled = l.color_is_float ? v * 255.0 : v;
          mesh.colors(static_cast<Eigen::Index>(i), c) =
              static_cast<std::uint8_t>(std::clamp(std::lround(scaled), 0L, 255L));
          break;
        }
        case Slot::Array:
          (*arrays[array_k++])(static_cast<Eigen::Index>(i), 0) = v;
          break;
        case Slot::Skip:
          break;
      }
    }
  }
  mesh.V = to_vertices(xyz);
}

// Appends the element's polygons, fan-triangulated, to `faces`.
template <class Cursor>
void read_faces(Cursor& cur, const Element& el, const fs::path& path, std::vector<int>& faces) {
  int index_prop = -1;
  for (std::size_t k = 0; k < el.properties.size(); ++k)
    if (el.properties[k].is_list && index_prop < 0) index_prop = static_cast<int>(k);
  if (index_prop < 0) fail(path, "header", "face element has no vertex index list");
  faces.reserve(3 * el.count);
  std::vector<int> poly;
  for (std::size_t i = 0; i < el.count; ++i) {
    const auto where = [&] { return "face " + std::to_string(i); };
    for (std::size_t k = 0; k < el.properties.size(); ++k) {
      const Property& p = el.properties[k];
      if (!p.is_list) {
        cur.read(p.type, "face", i);
        continue;
      }
      const std::size_t n = list_length(cur.read(p.count_type, "face", i), path, where());
      poly.clear();
      for (std::size_t j = 0; j < n; ++j) {
        const double idx = cur.read(p.type, "face", i);
        if (static_cast<int>(k) == index_prop) {
          if (idx < -2147483648.0 || idx > 2147483647.0) fail(path, where(), "vertex index out of range");
          poly.push_back(static_cast<int>(idx));
        }
      }
      if (static_cast<int>(k) == index_prop) {
        if (n < 3) fail(path, where(), "face has fewer than 3 vertices");
        add_polygon(poly, faces);
      }
    }
  }
}

template <class Cursor>
void skip_element(Cursor& cur, const Element& el, const fs::path& path) {
  for (std::size_t i = 0; i < el.count; ++i)
    for (const Property& p : el.properties) {
      if (p.is_list) {
        const std::size_t n =
            list_length(cur.read(p.count_type, el.name.c_str(), i), path, el.name + " " + std::to_string(i));
        for (std::size_t j = 0; j < n; ++j) cur.read(p.type, el.name.c_str(), i);
      } else {
        cur.read(p.type, el.name.c_str(), i);
      }
    }
}

template <class Cursor>
void read_body(Cursor& cur, const std::vector<Element>& elements, const fs::path& path, std::size_t body_size,
               Mesh& mesh) {
  // Every item takes at least one byte per property: a count beyond that is
  // a truncated (or corrupt) file, caught before allocating for it.
  for (const Element& el : elements)
    if (el.count > body_size / std::max<std::size_t>(1, el.properties.size()))
      fail(path, el.name + " element", "file is truncated (header announces " + std::to_string(el.count) + " items)",
           "the file ended early; re-export or copy it again");
  for (const char* name : {"vertex", "face"})
    if (std::count_if(elements.begin(), elements.end(), [&](const Element& e) { return e.name == name; }) > 1)
      fail(path, "header", std::string("more than one ") + name + " element", "re-export the mesh as one surface");
  std::vector<int> faces;
  for (const Element& el : elements) {
    if (el.name == "vertex")
      read_vertices(cur, el, path, mesh);
    else if (el.name == "face")
      read_faces(cur, el, path, faces);
    else
      skip_element(cur, el, path);
  }
  mesh.F = to_faces(faces);
}

}  // namespace

Mesh read_ply(const fs::path& path) {
  const std::string bytes = read_bytes(path);
  LineReader lines(bytes);
  std::string_view line;
  if (!lines.next(line) || line != "ply") fail(path, "header", "not a PLY file (missing 'ply' magic)");
  Format format = Format::Ascii;
  bool have_format = false, ended = false;
  std::vector<Element> elements;
  while (lines.next(line)) {
    Tokens t(line);
    std::string_view word;
    if (!t.next(word)) continue;
    const std::string where = "header line " + std::to_string(lines.line_number());
    if (word == "format") {
      std::string_view f;
      t.next(f);
      if (f == "ascii")
        format = Format::Ascii;
      else if (f == "binary_little_endian")
        format = Format::BinaryLittle;
      else if (f == "binary_big_endian")
        format = Format::BinaryBig;
      else
        fail(path, where, "unknown PLY format '" + std::string(f) + "'");
      have_format = true;
    } else if (word == "comment" || word == "obj_info") {
      continue;
    } else if (word == "element") {
      std::string_view name, count;
      long long n = 0;
      if (!t.next(name) || !t.next(count) || !parse_long(count, n) || n < 0)
        fail(path, where, "malformed element line");
      elements.push_back({std::string(name), static_cast<std::size_t>(n), {}});
    } else if (word == "property") {
      if (elements.empty()) fail(path, where, "property before any element");
      Property p;
      std::string_view a, b, c;
      if (!t.next(a)) fail(path, where, "malformed property line");
      if (a == "list") {
        p.is_list = true;
        if (!t.next(b) || !t.next(c) || !parse_type(b, p.count_type) || !parse_type(c, p.type))
          fail(path, where, "malformed list property");
      } else if (!parse_type(a, p.type)) {
        fail(path, where, "unknown property type '" + std::string(a) + "'");
      }
      std::string_view name;
      if (!t.next(name)) fail(path, where, "property without a name");
      p.name = std::string(name);
      elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      ended = true;
      break;
    } else {
      fail(path, where, "unexpected header keyword '" + std::string(word) + "'");
    }
  }
  if (!ended) fail(path, "header", "file is truncated (no end_header)");
  if (!have_format) fail(path, "header", "missing format line");
  const std::string_view body = std::string_view(bytes).substr(std::min(lines.position(), bytes.size()));
  Mesh mesh;
  if (format == Format::Ascii) {
    AsciiCursor cur(body, path);
    read_body(cur, elements, path, body.size(), mesh);
  } else {
    const bool big = format == Format::BinaryBig;
    BinaryCursor cur(body, big != (std::endian::native == std::endian::big), path);
    read_body(cur, elements, path, body.size(), mesh);
  }
  return mesh;
}

namespace {
std::string ply_name(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (c == ' ' || c == '\t') c = '_';
  return out;
}

// Column names for an array: "H" for one column, "Normals_0".. otherwise.
std::vector<std::string> column_names(const std::string& name, Eigen::Index cols) {
  std::vector<std::string> out;
  if (cols == 1)
    out.push_back(ply_name(name));
  else
    for (Eigen::Index c = 0; c < cols; ++c) out.push_back(ply_name(name) + "_" + std::to_string(c));
  return out;
}

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}
}  // namespace

void write_ply(const Mesh& mesh, const fs::path& tmp, bool ascii, const fs::path& target) {
  static_assert(std::endian::native == std::endian::little, "binary PLY writer assumes a little-endian host");
  std::string out;
  out += "ply\nformat ";
  out += ascii ? "ascii 1.0\n" : "binary_little_endian 1.0\n";
  out += "comment written by cranio, units mm, frame " + frame_name(mesh.frame) + "\n";
  out += "element vertex " + std::to_string(mesh.V.rows()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  const bool colors = mesh.has_colors();
  if (colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  for (const auto& [name, values] : mesh.arrays)
    for (const auto& col : column_names(name, values.cols())) out += "property double " + col + "\n";
  out += "element face " + std::to_string(mesh.F.rows()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";

  const std::size_t per_vertex = 24 + (colors ? 3 : 0) + 8 * mesh.arrays.size();
  out.reserve(out.size() + (ascii ? 3 : 1) * (per_vertex * static_cast<std::size_t>(mesh.V.rows()) +
                                              13 * static_cast<std::size_t>(mesh.F.rows())));
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v) {
    if (ascii) {
      for (int c = 0; c < 3; ++c) {
        if (c) out += ' ';
        append_double(out, mesh.V(v, c));
      }
      if (colors)
        for (int c = 0; c < 3; ++c) {
          out += ' ';
          append_int(out, mesh.colors(v, c));
        }
      for (const auto& [name, values] : mesh.arrays)
        for (Eigen::Index c = 0; c < values.cols(); ++c) {
          out += ' ';
          append_double(out, values(v, c));
        }
      out += '\n';
    } else {
      out.append(reinterpret_cast<const char*>(mesh.V.data() + 3 * v), 24);
      if (colors) out.append(reinterpret_cast<const char*>(mesh.colors.data() + 3 * v), 3);
      for (const auto& [name, values] : mesh.arrays)
        for (Eigen::Index c = 0; c < values.cols(); ++c) put(out, values(v, c));
    }
  }
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    if (ascii) {
      out += '3';
      for (int c = 0; c < 3; ++c) {
        out += ' ';
        append_int(out, mesh.F(f, c));
      }
      out += '\n';
    } else {
      out += static_cast<char>(3);
      out.append(reinterpret_cast<const char*>(mesh.F.data() + 3 * f), 12);
    }
  }
  write_bytes(tmp, out, target);
}

}  // namespace cranio::io
