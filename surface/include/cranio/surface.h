// The surface stage: per-vertex differential features of a head surface
// (thesis section 3.4). Iso-surface extraction, cleanup, outer-shell
// selection, smoothing and decimation join this header with issue 3.
//
// All quantities are in mm (areas mm^2, curvatures 1/mm and 1/mm^2) in the
// mesh's own frame. Curvature sign: convex with outward normals is
// positive (docs/conventions.md), k1 >= k2.
#pragma once

#include <cranio/core/mesh.h>

namespace cranio {

enum class CurvatureMethod {
  Jet,      // weighted polynomial ("jet") fit over a neighbourhood: robust to scan noise (default)
  OneRing,  // Meyer et al. 2003 discrete operators on the one-ring: cotangent mean curvature, angle deficit
};

struct FeatureOptions {
  bool area_weighted_normals = false;  // false: thesis 3.8, the plain mean of incident face normals
  CurvatureMethod curvature = CurvatureMethod::Jet;
  int jet_degree = 4;          // polynomial degree of the height-field fit, 2..4
  int jet_neighbours = 300;    // nearest vertices used by each fit (when jet_radius_mm = 0)
  double jet_radius_mm = 0.0;  // > 0: use every vertex within this distance instead
  // Neighbours whose normal is more than acos(jet_normal_cos) (37 degrees)
  // from the vertex's are left out: this shrinks the fit where the surface
  // turns fast (the torus tube, ears), keeping bias low while flat regions
  // average over all 300 points against noise. Measured in docs/features.md.
  double jet_normal_cos = 0.8;

  template <class V>
  void visit(V& v) {
    v("area_weighted_normals", area_weighted_normals);
    v.choice("curvature", curvature, {{"jet", CurvatureMethod::Jet}, {"one_ring", CurvatureMethod::OneRing}});
    v("jet_degree", jet_degree);
    v("jet_neighbours", jet_neighbours);
    v("jet_radius_mm", jet_radius_mm);
    v("jet_normal_cos", jet_normal_cos);
  }
};

// Per-vertex features.
//   face_normals   #F x 3 unit normals (thesis 3.7), zero rows for degenerate faces
//   vertex_normals #V x 3 unit normals (thesis 3.8, or area-weighted)
//   vertex_area    #V     one third of the incident face areas (thesis 3.9)
//   k1, k2, H, K   #V     principal, mean and Gaussian curvature
struct MeshFeatures {
  MatrixX3d face_normals;
  MatrixX3d vertex_normals;
  Eigen::VectorXd vertex_area;
  Eigen::VectorXd k1, k2, H, K;
  double total_area_mm2 = 0.0;
};

// Throws InputError for meshes without faces or with fewer than
// jet_neighbours vertices (jet method).
MeshFeatures compute_features(const Mesh& mesh, const FeatureOptions& options = {});

// Stores the features as per-vertex arrays "Normals", "area", "k1", "k2",
// "H", "K" (the names of VTP outputs and `cranio features`).
void attach_features(Mesh& mesh, const MeshFeatures& features);

}  // namespace cranio
