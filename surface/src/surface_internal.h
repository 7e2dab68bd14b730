// Private: the pieces compute_features() and smooth_mesh() assemble.
#pragma once

#include <cranio/surface.h>

#include <algorithm>
#include <cmath>

namespace cranio::surface_detail {

void normals_and_areas(const Mesh& mesh, bool area_weighted, MeshFeatures& out);
// Both fill k1, k2, H, K; they need vertex_normals (outward) and vertex_area.
void jet_curvature(const Mesh& mesh, const FeatureOptions& options, MeshFeatures& out);
void one_ring_curvature(const Mesh& mesh, MeshFeatures& out);

// Umbrella Laplacian or Taubin lambda/mu smoothing (options.method selects).
Mesh laplacian_smoothing(const Mesh& mesh, const SmoothingOptions& options);

// Stores H and K at vertex v with k1, k2 = H +- sqrt(max(0, H^2 - K)).
inline void set_curvature(MeshFeatures& out, Eigen::Index v, double H, double K) {
  const double disc = std::sqrt(std::max(0.0, H * H - K));
  out.H(v) = H;
  out.K(v) = K;
  out.k1(v) = H + disc;
  out.k2(v) = H - disc;
}

}  // namespace cranio::surface_detail
