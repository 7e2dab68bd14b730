// Hole filling after Liepa 2003 ("Filling holes in meshes"): each short
// boundary loop gets a minimum-area triangulation (dynamic programming over
// the loop, chords that are already mesh edges forbidden), which is refined
// by splitting long interior edges and Delaunay flips until its edges match
// the loop's, and then faired: the new vertices solve the bi-Laplacian
// equation L^2 x = 0 with the rest of the mesh fixed, so the patch continues
// the surrounding surface smoothly. Uniform (umbrella) weights: the patch is
// near-regular by construction, and the cotangent weights' sensitivity to
// its first, flat triangulation is avoided.
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>
#include <unordered_set>

namespace cranio {
namespace {

using Tri = std::array<int, 3>;
long long edge_key(long long a, long long b) {
  return std::min(a, b) << 32 | std::max(a, b);
}

double tri_area(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * (b - a).cross(c - a).norm();
}

// Minimum-area triangulation of the polygon `loop` (global vertex ids in
// the faces' orientation). The triangles are wound against the loop, so that
// they continue the mesh's orientation across its boundary edges. Empty when
// every triangulation needs a chord that is already an edge of the mesh.
std::vector<Tri> min_area_triangulation(const std::vector<int>& loop, const std::vector<Eigen::Vector3d>& P,
                                        const std::unordered_set<long long>& edges) {
  const auto n = static_cast<int>(loop.size());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> w(static_cast<std::size_t>(n * n), inf);
  std::vector<int> best(static_cast<std::size_t>(n * n), -1);
  auto at = [n](int i, int k) { return static_cast<std::size_t>(i * n + k); };
  for (int i = 0; i + 1 < n; ++i) w[at(i, i + 1)] = 0.0;
  auto chord_ok = [&](int i, int k) {
    return k == i + 1 || (i == 0 && k == n - 1) || !edges.contains(edge_key(loop[i], loop[k]));
  };
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i) {
      const int k = i + len;
      if (!chord_ok(i, k)) continue;
      for (int m = i + 1; m < k; ++m) {
        const double c = w[at(i, m)] + w[at(m, k)] + tri_area(P[loop[i]], P[loop[m]], P[loop[k]]);
        if (c < w[at(i, k)]) {
          w[at(i, k)] = c;
          best[at(i, k)] = m;
        }
      }
    }
  std::vector<Tri> out;
  if (!std::isfinite(w[at(0, n - 1)])) return out;
  std::vector<std::pair<int, int>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [i, k] = stack.back();
    stack.pop_back();
    if (k - i < 2) continue;
    const int m = best[at(i, k)];
    out.push_back({loop[k], loop[m], loop[i]});
    stack.emplace_back(i, m);
    stack.emplace_back(m, k);
  }
  return out;
}

double angle_at(const Eigen::Vector3d& apex, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a - apex, v = b - apex;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// Splits interior patch edges longer than `limit` at their midpoints, then
// flips interior edges that are not locally Delaunay, for up to `rounds`
// rounds. `mesh_edges` holds the edges of the whole mesh and is kept up to
// date, so that no flip creates an edge twice.
void refine_patch(std::vector<Tri>& patch, std::vector<Eigen::Vector3d>& P, std::unordered_set<long long>& mesh_edges,
                  double limit, int rounds) {
  for (int round = 0; round < rounds; ++round) {
    std::unordered_map<long long, std::vector<int>> faces_of;
    for (std::size_t f = 0; f < patch.size(); ++f)
      for (int k = 0; k < 3; ++k) faces_of[edge_key(patch[f][k], patch[f][(k + 1) % 3])].push_back(static_cast<int>(f));
    std::vector<std::pair<double, long long>> longs;
    for (const auto& [e, fs] : faces_of) {
      if (fs.size() != 2) continue;
      const double len = (P[static_cast<std::size_t>(e >> 32)] - P[static_cast<std::size_t>(e & 0xFFFFFFFF)]).norm();
      if (len > limit) longs.emplace_back(len, e);
    }
    if (longs.empty()) break;
    std::sort(longs.begin(), longs.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    std::vector<char> touched(patch.size(), 0);
    for (const auto& [len, e] : longs) {
      const auto& fs = faces_of[e];
      if (touched[static_cast<std::size_t>(fs[0])] || touched[static_cast<std::size_t>(fs[1])]) continue;
      const int a = static_cast<int>(e >> 32), b = static_cast<int>(e & 0xFFFFFFFF);
      const int m = static_cast<int>(P.size());
      P.push_back(0.5 * (P[static_cast<std::size_t>(a)] + P[static_cast<std::size_t>(b)]));
      mesh_edges.erase(e);
      for (int f : fs) {
        Tri t = patch[static_cast<std::size_t>(f)];
        while (!((t[0] == a && t[1] == b) || (t[0] == b && t[1] == a))) std::rotate(t.begin(), t.begin() + 1, t.end());
        // t = (u, v, c) with {u, v} = {a, b}: (u, m, c) and (m, v, c).
        patch[static_cast<std::size_t>(f)] = {t[0], m, t[2]};
        patch.push_back({m, t[1], t[2]});
        touched[static_cast<std::size_t>(f)] = 1;
        mesh_edges.insert(edge_key(t[0], m));
        mesh_edges.insert(edge_key(m, t[1]));
        mesh_edges.insert(edge_key(m, t[2]));
      }
    }
    // Delaunay flips over the refined patch, a bounded number of sweeps.
    for (int sweep = 0; sweep < 4; ++sweep) {
      std::unordered_map<long long, std::vector<int>> adj;
      for (std::size_t f = 0; f < patch.size(); ++f)
        for (int k = 0; k < 3; ++k) adj[edge_key(patch[f][k], patch[f][(k + 1) % 3])].push_back(static_cast<int>(f));
      std::vector<char> done(patch.size(), 0);
      int flips = 0;
      for (const auto& [e, fs] : adj) {
        if (fs.size() != 2 || done[static_cast<std::size_t>(fs[0])] || done[static_cast<std::size_t>(fs[1])]) continue;
        Tri t1 = patch[static_cast<std::size_t>(fs[0])], t2 = patch[static_cast<std::size_t>(fs[1])];
        const int a = static_cast<int>(e >> 32), b = static_cast<int>(e & 0xFFFFFFFF);
        while (!(t1[0] == a || t1[0] == b) || !(t1[1] == a || t1[1] == b))
          std::rotate(t1.begin(), t1.begin() + 1, t1.end());
        // t1 = (u, v, c); t2 holds v -> u and its third vertex d.
        const int u = t1[0], v = t1[1], c = t1[2];
        int d = -1;
        for (int k = 0; k < 3; ++k)
          if (t2[k] != u && t2[k] != v) d = t2[k];
        if (d < 0 || c == d || mesh_edges.contains(edge_key(c, d))) continue;
        const auto& Pu = P[static_cast<std::size_t>(u)];
        const auto& Pv = P[static_cast<std::size_t>(v)];
        const auto& Pc = P[static_cast<std::size_t>(c)];
        const auto& Pd = P[static_cast<std::size_t>(d)];
        if (angle_at(Pc, Pu, Pv) + angle_at(Pd, Pu, Pv) <= std::numbers::pi + 1e-9) continue;
        // Flipped faces (u, d, c) and (v, c, d) keep the orientation.
        patch[static_cast<std::size_t>(fs[0])] = {u, d, c};
        patch[static_cast<std::size_t>(fs[1])] = {v, c, d};
        done[static_cast<std::size_t>(fs[0])] = done[static_cast<std::size_t>(fs[1])] = 1;
        mesh_edges.erase(e);
        mesh_edges.insert(edge_key(c, d));
        ++flips;
      }
      if (flips == 0) break;
    }
  }
}

// Solves L^2 x = 0 at the vertices n0.. (the new ones) with the others
// fixed, for the positions and for every attribute column. `values`: #V x k.
Eigen::MatrixXd biharmonic_fill(const MatrixX3i& F, Eigen::Index n0, const Eigen::MatrixXd& values) {
  const Eigen::Index nv = values.rows(), nu = nv - n0;
  std::vector<std::vector<int>> nbr(static_cast<std::size_t>(nv));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      nbr[static_cast<std::size_t>(F(f, k))].push_back(F(f, (k + 1) % 3));
      nbr[static_cast<std::size_t>(F(f, (k + 1) % 3))].push_back(F(f, k));
    }
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index i = 0; i < nv; ++i) {
    auto& n = nbr[static_cast<std::size_t>(i)];
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    t.emplace_back(i, i, 1.0);
    for (int j : n) t.emplace_back(i, j, -1.0 / static_cast<double>(n.size()));
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> L(nv, nv);
  L.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = L.bottomRows(nu);
  const Eigen::SparseMatrix<double> A2 = (rows * L).eval();  // nu x nv
  const Eigen::SparseMatrix<double> Auu = A2.rightCols(nu);
  const Eigen::SparseMatrix<double> Auk = A2.leftCols(n0);
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(Auu);
  if (lu.info() != Eigen::Success)
    throw InputError("the hole patch cannot be faired (singular system)", {{}, {}, "[mesh.fill_holes] fair"},
                     "fill the holes with fair = false, or clean the mesh first");
  const Eigen::MatrixXd rhs = -(Auk * values.topRows(n0));
  return lu.solve(rhs);
}

}  // namespace

Mesh fill_holes(const Mesh& mesh, const HoleFillingOptions& o, HoleFillingReport* report) {
  if (!(o.max_perimeter_mm >= 0.0))
    throw InputError("max_perimeter_mm must be >= 0", {{}, {}, "[mesh.fill_holes] max_perimeter_mm"});
  HoleFillingReport r;
  std::vector<Eigen::Vector3d> P(static_cast<std::size_t>(mesh.V.rows()));
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) P[static_cast<std::size_t>(i)] = mesh.V.row(i).transpose();
  std::unordered_set<long long> edges;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) edges.insert(edge_key(mesh.F(f, k), mesh.F(f, (k + 1) % 3)));
  std::vector<Tri> added;
  for (const BoundaryLoop& loop : boundary_loops(mesh)) {
    ++r.holes_found;
    if (loop.perimeter_mm > o.max_perimeter_mm) {
      r.open_perimeters_mm.push_back(loop.perimeter_mm);
      continue;
    }
    std::vector<Tri> patch = min_area_triangulation(loop.vertices, P, edges);
    if (patch.empty()) {
      r.open_perimeters_mm.push_back(loop.perimeter_mm);
      continue;
    }
    for (const Tri& tr : patch)
      for (int k = 0; k < 3; ++k) edges.insert(edge_key(tr[k], tr[(k + 1) % 3]));
    const double mean_edge = loop.perimeter_mm / static_cast<double>(loop.vertices.size());
    refine_patch(patch, P, edges, o.split_ratio * mean_edge, o.max_refine_rounds);
    added.insert(added.end(), patch.begin(), patch.end());
    ++r.holes_filled;
  }
  std::sort(r.open_perimeters_mm.rbegin(), r.open_perimeters_mm.rend());
  Mesh out = mesh;
  const Eigen::Index n0 = mesh.V.rows(), nv = static_cast<Eigen::Index>(P.size());
  out.V.conservativeResize(nv, 3);
  for (Eigen::Index i = n0; i < nv; ++i) out.V.row(i) = P[static_cast<std::size_t>(i)].transpose();
  out.F.conservativeResize(mesh.F.rows() + static_cast<Eigen::Index>(added.size()), 3);
  for (std::size_t f = 0; f < added.size(); ++f)
    out.F.row(mesh.F.rows() + static_cast<Eigen::Index>(f)) << added[f][0], added[f][1], added[f][2];
  r.vertices_added = nv - n0;
  r.faces_added = static_cast<long long>(added.size());
  if (nv > n0) {
    // One solve for the positions and every attribute: the columns share the system.
    Eigen::Index cols = 3 + (mesh.has_colors() ? 3 : 0);
    for (const auto& [name, a] : mesh.arrays) cols += a.cols();
    Eigen::MatrixXd values = Eigen::MatrixXd::Zero(nv, cols);
    values.topLeftCorner(n0, 3) = mesh.V;
    Eigen::Index c = 3;
    if (mesh.has_colors()) {
      values.block(0, c, n0, 3) = mesh.colors.cast<double>();
      c += 3;
    }
    for (const auto& [name, a] : mesh.arrays) {
      if (a.rows() == n0) values.block(0, c, n0, a.cols()) = a;
      c += a.cols();
    }
    const Eigen::MatrixXd x = biharmonic_fill(out.F, n0, values);
    if (o.fair) out.V.bottomRows(nv - n0) = x.leftCols(3);
    c = 3;
    if (mesh.has_colors()) {
      out.colors.conservativeResize(nv, 3);
      out.colors.bottomRows(nv - n0) = x.middleCols(c, 3).array().round().max(0.0).min(255.0).cast<std::uint8_t>();
      c += 3;
    }
    for (auto& [name, a] : out.arrays) {
      if (a.rows() == n0) {
        a.conservativeResize(nv, a.cols());
        a.bottomRows(nv - n0) = x.middleCols(c, a.cols());
      }
      c += a.cols();
    }
  }
  for (std::size_t f = 0; f < added.size(); ++f) {
    const auto& t = added[f];
    r.filled_area_mm2 +=
        tri_area(out.V.row(t[0]).transpose(), out.V.row(t[1]).transpose(), out.V.row(t[2]).transpose());
  }
  if (report != nullptr) *report = r;
  return out;
}

}  // namespace cranio
