// STL, ASCII and binary. STL stores each triangle's corners separately, so
// identical corners are merged back into shared vertices on reading.
#include <cstring>
#include <unordered_map>

#include "io_common.h"

namespace cranio::io {
namespace fs = std::filesystem;
namespace {

struct Key {
  double x, y, z;
  bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::uint64_t h[3];
    std::memcpy(&h[0], &k.x, 8);
    std::memcpy(&h[1], &k.y, 8);
    std::memcpy(&h[2], &k.z, 8);
    return static_cast<std::size_t>(h[0] * 0x9E3779B97F4A7C15ULL ^ (h[1] + 0x7F4A7C159E3779B9ULL) * 31 ^ h[2] * 131);
  }
};

class CornerMerger {
 public:
  explicit CornerMerger(std::size_t expected) { index_.reserve(expected); }
  int add(double x, double y, double z) {
    // -0.0 and 0.0 are the same corner.
    const Key k{x + 0.0, y + 0.0, z + 0.0};
    auto [it, inserted] = index_.try_emplace(k, static_cast<int>(xyz_.size() / 3));
    if (inserted) xyz_.insert(xyz_.end(), {x, y, z});
    return it->second;
  }
  std::vector<double>& xyz() { return xyz_; }

 private:
  std::unordered_map<Key, int, KeyHash> index_;
  std::vector<double> xyz_;
};

}  // namespace

Mesh read_stl(const fs::path& path) {
  const std::string bytes = read_bytes(path);
  std::vector<int> faces;
  Mesh mesh;
  bool binary = false;
  std::uint32_t n = 0;
  if (bytes.size() >= 84) {
    std::memcpy(&n, bytes.data() + 80, 4);
    binary = bytes.size() == 84 + 50ULL * n;
  }
  const bool looks_ascii = bytes.compare(0, 5, "solid") == 0 && bytes.find("facet") != std::string::npos;
  if (binary || (!looks_ascii && bytes.size() >= 84)) {
    if (bytes.size() < 84 + 50ULL * n)
      fail(path, "triangle " + std::to_string((bytes.size() - 84) / 50),
           "file is truncated (header announces " + std::to_string(n) + " triangles)", "re-export the mesh");
    CornerMerger merge(n);
    faces.reserve(3ULL * n);
    for (std::uint32_t t = 0; t < n; ++t) {
      const char* rec = bytes.data() + 84 + 50ULL * t + 12;  // skip the facet normal
      float c[9];
      std::memcpy(c, rec, sizeof c);
      for (int k = 0; k < 3; ++k) faces.push_back(merge.add(c[3 * k], c[3 * k + 1], c[3 * k + 2]));
    }
    mesh.V = to_vertices(merge.xyz());
  } else if (looks_ascii) {
    CornerMerger merge(bytes.size() / 100);
    Tokens t(bytes);
    std::string_view tok;
    std::vector<int> poly;
    std::size_t facet = 0;
    while (t.next(tok)) {
      if (tok == "vertex") {
        double p[3];
        for (double& v : p) {
          std::string_view num;
          if (!t.next(num)) fail(path, "facet " + std::to_string(facet), "file is truncated");
          if (!parse_double(num, v))
            fail(path, "facet " + std::to_string(facet), "cannot parse '" + std::string(num) + "'");
        }
        poly.push_back(merge.add(p[0], p[1], p[2]));
      } else if (tok == "endloop") {
        if (poly.size() < 3) fail(path, "facet " + std::to_string(facet), "facet has fewer than 3 vertices");
        add_polygon(poly, faces);
        poly.clear();
        ++facet;
      }
    }
    if (!poly.empty()) fail(path, "facet " + std::to_string(facet), "file is truncated (unterminated facet)");
    mesh.V = to_vertices(merge.xyz());
  } else {
    fail(path, {}, "not an STL file (too short for binary, no 'solid ... facet' text)");
  }
  mesh.F = to_faces(faces);
  return mesh;
}

void write_stl(const Mesh& mesh, const fs::path& tmp, bool ascii, const fs::path& target) {
  std::string out;
  auto normal = [&](Eigen::Index f) {
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    return n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  };
  if (ascii) {
    out = "solid cranio\n";
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      const Eigen::Vector3d n = normal(f);
      out += "facet normal ";
      for (int c = 0; c < 3; ++c) {
        append_double(out, n[c]);
        out += ' ';
      }
      out += "\nouter loop\n";
      for (int k = 0; k < 3; ++k) {
        out += "vertex";
        for (int c = 0; c < 3; ++c) {
          out += ' ';
          append_double(out, mesh.V(mesh.F(f, k), c));
        }
        out += '\n';
      }
      out += "endloop\nendfacet\n";
    }
    out += "endsolid cranio\n";
  } else {
    out.assign(80, '\0');
    const std::string header = "cranio binary STL, units mm, frame " + frame_name(mesh.frame);
    out.replace(0, std::min<std::size_t>(header.size(), 79), header.substr(0, 79));
    const auto n = static_cast<std::uint32_t>(mesh.F.rows());
    out.append(reinterpret_cast<const char*>(&n), 4);
    for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
      float rec[12];
      const Eigen::Vector3d nn = normal(f);
      for (int c = 0; c < 3; ++c) rec[c] = static_cast<float>(nn[c]);
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) rec[3 + 3 * k + c] = static_cast<float>(mesh.V(mesh.F(f, k), c));
      out.append(reinterpret_cast<const char*>(rec), sizeof rec);
      out.append(2, '\0');
    }
  }
  write_bytes(tmp, out, target);
}

}  // namespace cranio::io
