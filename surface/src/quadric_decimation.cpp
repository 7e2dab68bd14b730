// decimate_mesh: quadric-error edge collapse (Garland & Heckbert 1997) by
// meshoptimizer's simplifier (fast: bench/bench_surface measures the
// thesis's case, 165k -> 16k faces), followed by a repair of the folds it can
// leave, so that the output is manifold.
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <meshoptimizer.h>
#include <algorithm>
#include <array>
#include <vector>

namespace cranio {

void check_decimation_options(const DecimationOptions& options, const std::string& section) {
  const auto bad = [&](const std::string& key, const std::string& problem) {
    throw ConfigError(key + " " + problem, ErrorContext("", "", section + " " + key));
  };
  if (options.target_vertices < 0) bad("target_vertices", "must be 0 (off) or more");
  if (options.target_faces < 0) bad("target_faces", "must be 0 (off) or more");
  if (!(options.max_error > 0)) bad("max_error", "must be positive");
  if (!(options.repair_min_fragment >= 0.0 && options.repair_min_fragment <= 1.0))
    bad("repair_min_fragment", "must be in [0, 1]");
}

Mesh decimate_mesh(const Mesh& mesh, const DecimationOptions& options) {
  check_decimation_options(options, "decimation");
  const bool by_faces = options.target_faces > 0;
  if (by_faces ? options.target_faces >= mesh.F.rows()
               : (options.target_vertices == 0 || options.target_vertices >= mesh.V.rows()))
    return mesh;
  if (mesh.F.rows() == 0) return mesh;
  if (by_faces ? options.target_faces < 200 : options.target_vertices < 100)
    throw InputError(
        by_faces ? "target_faces must be 0 (off) or at least 200" : "target_vertices must be 0 (off) or at least 100",
        ErrorContext("", "", by_faces ? "decimation target_faces" : "decimation target_vertices"));
  const auto nv = static_cast<std::size_t>(mesh.V.rows());
  const Eigen::RowVector3d centre = mesh.V.colwise().mean();
  std::vector<float> pos(3 * nv);
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k)
      pos[3 * v + static_cast<std::size_t>(k)] =
          static_cast<float>(mesh.V(static_cast<Eigen::Index>(v), k) - centre[k]);
  std::vector<unsigned> idx(static_cast<std::size_t>(3 * mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) idx[static_cast<std::size_t>(3 * f + k)] = static_cast<unsigned>(mesh.F(f, k));
  // Faces per vertex of the input carries over (about 2 for a closed surface).
  const double ratio = static_cast<double>(mesh.F.rows()) / static_cast<double>(mesh.V.rows());
  const auto target_faces = by_faces ? static_cast<std::size_t>(options.target_faces)
                                     : static_cast<std::size_t>(ratio * options.target_vertices);
  std::vector<unsigned> out_idx(idx.size());
  float error = 0.0f;
  const std::size_t n =
      meshopt_simplify(out_idx.data(), idx.data(), idx.size(), pos.data(), nv, 3 * sizeof(float), 3 * target_faces,
                       static_cast<float>(options.max_error), meshopt_SimplifyLockBorder, &error);
  out_idx.resize(n);
  // The simplifier can fold a thin region into two coincident faces of
  // opposite winding (a zero-volume fin), which makes their edges
  // non-manifold. Both faces of such a pair are dropped; the sheets on
  // either side then meet along manifold edges again.
  {
    std::vector<std::pair<std::array<unsigned, 3>, std::size_t>> key(n / 3);
    for (std::size_t f = 0; f < n / 3; ++f) {
      std::array<unsigned, 3> t{out_idx[3 * f], out_idx[3 * f + 1], out_idx[3 * f + 2]};
      std::sort(t.begin(), t.end());
      key[f] = {t, f};
    }
    std::sort(key.begin(), key.end());
    std::vector<char> drop(n / 3, 0);
    for (std::size_t i = 0; i + 1 < key.size();) {
      std::size_t j = i;
      while (j < key.size() && key[j].first == key[i].first) ++j;
      if (j - i >= 2)
        for (std::size_t k = i; k < j; ++k) drop[key[k].second] = 1;
      i = j;
    }
    std::size_t w = 0;
    for (std::size_t f = 0; f < n / 3; ++f) {
      if (drop[f]) continue;
      for (int k = 0; k < 3; ++k)
        out_idx[3 * w + static_cast<std::size_t>(k)] = out_idx[3 * f + static_cast<std::size_t>(k)];
      ++w;
    }
    out_idx.resize(3 * w);
  }
  const std::size_t kept = out_idx.size();
  std::vector<int> remap(nv, -1);
  Mesh out;
  out.frame = mesh.frame;
  out.F.resize(static_cast<Eigen::Index>(kept / 3), 3);
  int count = 0;
  for (std::size_t i = 0; i < kept; ++i) {
    int& m = remap[out_idx[i]];
    if (m < 0) m = count++;
    out.F(static_cast<Eigen::Index>(i / 3), static_cast<int>(i % 3)) = m;
  }
  out.V.resize(count, 3);
  for (std::size_t v = 0; v < nv; ++v)
    if (remap[v] >= 0) out.V.row(remap[v]) = mesh.V.row(static_cast<Eigen::Index>(v));
  // The few remaining pinched edges and vertices are split by the CGAL
  // repair, so that the result is always manifold.
  CleanupOptions repair;
  repair.keep_largest_component = false;
  repair.min_component_fraction = options.repair_min_fragment;
  Mesh repaired = cleanup_mesh(out, repair);
  // Kept vertices keep their positions: colours and arrays follow them.
  if (mesh.has_colors() || !mesh.arrays.empty()) carry_vertex_attributes(mesh, repaired);
  return repaired;
}

}  // namespace cranio
