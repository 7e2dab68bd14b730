// Small topology helpers shared by the surface stage's algorithms.
#pragma once

#include <cranio/core/mesh.h>

#include <array>
#include <vector>

namespace cranio::surface_detail {

// For each face and each of its edges (k -> k+1), the face across that edge,
// or -1 on a boundary. On a non-manifold edge one of the other faces is given.
std::vector<std::array<int, 3>> face_neighbours(const MatrixX3i& F);

// Component label per face (faces joined across shared edges), restricted to
// faces with keep[f] != 0; others get -1. Labels are 0..count-1.
std::vector<int> face_components(const std::vector<std::array<int, 3>>& neighbours, const std::vector<char>& keep,
                                 int& count);

// The submesh of faces with keep[f] != 0, with unused vertices dropped;
// colours and per-vertex arrays follow their vertices.
Mesh submesh(const Mesh& mesh, const std::vector<char>& keep);

}  // namespace cranio::surface_detail
