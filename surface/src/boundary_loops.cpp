// Boundary loops: the directed edges a -> b of a face whose twin b -> a no
// face has, chained head to tail. On an edge-manifold, consistently
// oriented mesh each boundary vertex has one outgoing boundary edge, so the
// chains are simple cycles in the faces' orientation.
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace cranio {

std::vector<BoundaryLoop> boundary_loops(const Mesh& mesh) {
  auto key = [](long long a, long long b) { return a << 32 | b; };
  std::unordered_set<long long> directed;
  directed.reserve(static_cast<std::size_t>(3 * mesh.F.rows()));
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) directed.insert(key(mesh.F(f, k), mesh.F(f, (k + 1) % 3)));
  // Outgoing boundary edge per vertex; a pinched vertex (two outgoing) keeps
  // a list and its loops are chained through it in turn.
  std::unordered_map<int, std::vector<int>> next;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.F(f, k), b = mesh.F(f, (k + 1) % 3);
      if (!directed.contains(key(b, a))) next[a].push_back(b);
    }
  std::vector<int> starts;
  starts.reserve(next.size());
  for (const auto& [v, out] : next) starts.push_back(v);
  std::sort(starts.begin(), starts.end());  // deterministic loop order
  std::vector<BoundaryLoop> loops;
  for (int s : starts) {
    while (!next[s].empty()) {
      BoundaryLoop loop;
      int v = s;
      // A chain that does not return to its start (a mesh that is not
      // edge-manifold) is cut off after visiting every boundary edge once.
      for (std::size_t guard = 0; guard <= directed.size(); ++guard) {
        auto& out = next[v];
        if (out.empty()) break;
        const int w = out.back();
        out.pop_back();
        loop.vertices.push_back(v);
        loop.perimeter_mm += (mesh.V.row(w) - mesh.V.row(v)).norm();
        v = w;
        if (v == s) break;
      }
      if (v == s && loop.vertices.size() >= 3) loops.push_back(std::move(loop));
    }
  }
  return loops;
}

}  // namespace cranio
