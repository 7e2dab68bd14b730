// Private: the pieces compute_features() assembles.
#pragma once

#include <cranio/surface.h>

namespace cranio::surface_detail {

void normals_and_areas(const Mesh& mesh, bool area_weighted, MeshFeatures& out);
// Both fill k1, k2, H, K; they need vertex_normals (outward) and vertex_area.
void jet_curvature(const Mesh& mesh, const FeatureOptions& options, MeshFeatures& out);
void one_ring_curvature(const Mesh& mesh, MeshFeatures& out);

}  // namespace cranio::surface_detail
