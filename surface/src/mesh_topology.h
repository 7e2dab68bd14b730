// Small topology helpers shared by the surface stage's algorithms.
#pragma once

#include <cranio/core/mesh.h>

#include <algorithm>
#include <array>
#include <numeric>
#include <vector>

namespace cranio::surface_detail {

// Disjoint sets over 0..n-1 with path halving; the smaller index is the root.
struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
      x = parent[static_cast<std::size_t>(x)];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

// Every use of an undirected edge by a face, as (min << 32 | max, 3 f + k)
// for the edge k -> k+1 of face f, sorted: the uses of one edge are adjacent.
// Faces with (*usable)[f] == 0 are left out (all are used when null).
std::vector<std::pair<long long, int>> sorted_edge_uses(const MatrixX3i& F, const std::vector<char>* usable);

// For each face and each of its edges (k -> k+1), the face across that edge,
// or -1 on a boundary. On a non-manifold edge one of the other faces is given.
std::vector<std::array<int, 3>> face_neighbours(const MatrixX3i& F);

// Component label per face (faces joined across shared edges), restricted to
// faces with keep[f] != 0; others get -1. Labels are 0..count-1.
std::vector<int> face_components(const std::vector<std::array<int, 3>>& neighbours, const std::vector<char>& keep,
                                 int& count);

// The submesh of faces with keep[f] != 0, with unused vertices dropped and
// the others in their order; colours and per-vertex arrays follow them.
Mesh submesh(const Mesh& mesh, const std::vector<char>& keep);

// Whether the triangles with usable[f] != 0 already form a clean,
// consistently oriented manifold: no face of (nearly) zero area, i.e.
// |e1 x e2|^2 <= relative_area2 |e1|^2 |e2|^2, no two vertices at the same
// point, every edge in at most two faces and then in opposite directions, no
// duplicate faces, one fan of faces per vertex. Fills `neighbours` as
// face_neighbours does when it returns true.
bool is_clean_manifold(const MatrixX3d& V, const MatrixX3i& F, const std::vector<char>& usable,
                       std::vector<std::array<int, 3>>& neighbours, double relative_area2);

}  // namespace cranio::surface_detail
