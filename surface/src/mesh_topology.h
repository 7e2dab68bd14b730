// Small topology helpers shared by the surface stage's algorithms.
#pragma once

#include <cranio/core/mesh.h>

#include <vector>

namespace cranio::surface_detail {

// Component label per face (faces joined across shared edges), restricted to
// faces with keep[f] != 0; others get -1. Labels are 0..count-1.
std::vector<int> face_components(const MatrixX3i& F, const std::vector<char>& keep, int& count);

// The submesh of faces with keep[f] != 0, with unused vertices dropped.
Mesh submesh(const Mesh& mesh, const std::vector<char>& keep);

}  // namespace cranio::surface_detail
