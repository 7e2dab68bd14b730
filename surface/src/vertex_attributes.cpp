// Carrying colours and per-vertex arrays across a change of topology.
// Cleanup and decimation keep vertex positions exactly (they merge, split
// and drop vertices but never move them), so an exact position match finds
// each output vertex's source; the nearest input vertex covers the rest.
#include <cranio/core/kd_tree.h>
#include <cranio/surface.h>
#include <algorithm>
#include <cstring>
#include <unordered_map>

namespace cranio {
namespace {

struct PositionHash {
  std::size_t operator()(const Eigen::RowVector3d& p) const {
    std::size_t h = 0;
    for (int k = 0; k < 3; ++k) {
      std::uint64_t bits = 0;
      const double x = p[k] == 0.0 ? 0.0 : p[k];  // -0 and +0 alike
      std::memcpy(&bits, &x, sizeof bits);
      h ^= std::hash<std::uint64_t>{}(bits) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return h;
  }
};

}  // namespace

void carry_vertex_attributes(const Mesh& from, Mesh& to, const std::vector<std::string>& drop) {
  const Eigen::Index nv = to.V.rows();
  std::vector<Eigen::Index> source(static_cast<std::size_t>(nv), -1);
  std::unordered_map<Eigen::RowVector3d, Eigen::Index, PositionHash> at;
  at.reserve(static_cast<std::size_t>(from.V.rows()));
  for (Eigen::Index i = 0; i < from.V.rows(); ++i) at.emplace(from.V.row(i), i);
  bool all_exact = true;
  for (Eigen::Index i = 0; i < nv; ++i) {
    auto it = at.find(to.V.row(i));
    if (it != at.end())
      source[static_cast<std::size_t>(i)] = it->second;
    else
      all_exact = false;
  }
  if (!all_exact && from.V.rows() > 0) {
    const KdTree tree(from.V);
    for (Eigen::Index i = 0; i < nv; ++i)
      if (source[static_cast<std::size_t>(i)] < 0) {
        const Eigen::Vector3d q = to.V.row(i).transpose();
        source[static_cast<std::size_t>(i)] = tree.nearest(q.data()).first;
      }
  }
  if (from.V.rows() == 0) return;
  if (from.has_colors()) {
    to.colors.resize(nv, 3);
    for (Eigen::Index i = 0; i < nv; ++i) to.colors.row(i) = from.colors.row(source[static_cast<std::size_t>(i)]);
  }
  for (const auto& [name, a] : from.arrays) {
    if (a.rows() != from.V.rows() || std::find(drop.begin(), drop.end(), name) != drop.end()) continue;
    Eigen::MatrixXd& b = to.arrays[name];
    b.resize(nv, a.cols());
    for (Eigen::Index i = 0; i < nv; ++i) b.row(i) = a.row(source[static_cast<std::size_t>(i)]);
  }
}

}  // namespace cranio
