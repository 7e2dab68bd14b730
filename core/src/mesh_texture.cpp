// Keeping a mesh's texture through the operations that keep its faces.
#include <cranio/core/mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

namespace cranio {
namespace {

// Exact positions: cleanup and crops never move a vertex.
using Key = std::array<double, 9>;

struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::size_t h = 0;
    for (double x : k) {
      std::uint64_t bits = 0;
      const double y = x == 0.0 ? 0.0 : x;  // -0 and +0 alike
      std::memcpy(&bits, &y, sizeof bits);
      h ^= std::hash<std::uint64_t>{}(bits) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return h;
  }
};

// The face's corners sorted by position, and the corner order that sorts them.
Key face_key(const MatrixX3d& V, const Eigen::RowVector3i& f, std::array<int, 3>& order) {
  order = {0, 1, 2};
  auto less = [&](int a, int b) {
    const auto pa = V.row(f[a]), pb = V.row(f[b]);
    return std::lexicographical_compare(pa.data(), pa.data() + 3, pb.data(), pb.data() + 3);
  };
  std::sort(order.begin(), order.end(), less);
  Key k{};
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) k[static_cast<std::size_t>(3 * c + d)] = V(f[order[static_cast<std::size_t>(c)]], d);
  return k;
}

}  // namespace

void flip_faces(Mesh& mesh) {
  mesh.F.col(1).swap(mesh.F.col(2));
  if (mesh.texture.FUV.rows() == mesh.F.rows()) mesh.texture.FUV.col(1).swap(mesh.texture.FUV.col(2));
}

bool carry_face_texture(const Mesh& from, Mesh& to) {
  to.texture = {};
  if (!from.has_uv()) return false;
  std::unordered_map<Key, Eigen::Index, KeyHash> faces;
  faces.reserve(static_cast<std::size_t>(from.F.rows()));
  std::array<int, 3> order{};
  std::vector<std::array<int, 3>> orders(static_cast<std::size_t>(from.F.rows()));
  for (Eigen::Index f = 0; f < from.F.rows(); ++f) {
    faces.emplace(face_key(from.V, from.F.row(f), order), f);
    orders[static_cast<std::size_t>(f)] = order;
  }
  MatrixX3i FUV(to.F.rows(), 3);
  for (Eigen::Index f = 0; f < to.F.rows(); ++f) {
    const Key k = face_key(to.V, to.F.row(f), order);
    const auto it = faces.find(k);
    if (it == faces.end()) return false;
    const std::array<int, 3>& src = orders[static_cast<std::size_t>(it->second)];
    for (int c = 0; c < 3; ++c)
      FUV(f, order[static_cast<std::size_t>(c)]) = from.texture.FUV(it->second, src[static_cast<std::size_t>(c)]);
  }
  to.texture = from.texture;
  to.texture.FUV = std::move(FUV);
  return true;
}

Eigen::MatrixXd vertex_uv(const Mesh& mesh) {
  Eigen::MatrixXd uv = Eigen::MatrixXd::Constant(mesh.V.rows(), 2, std::numeric_limits<double>::quiet_NaN());
  if (!mesh.has_uv()) return uv;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.F(f, c);
      if (std::isnan(uv(v, 0))) uv.row(v) = mesh.texture.UV.row(mesh.texture.FUV(f, c));
    }
  return uv;
}

}  // namespace cranio
