#include <cranio/core/error.h>

#include "surface_internal.h"

namespace cranio {

MeshFeatures compute_features(const Mesh& mesh, const FeatureOptions& options) {
  if (mesh.F.rows() == 0) throw InputError("mesh has no faces", {{}, {}, "features"}, "give a triangle mesh");
  MeshFeatures out;
  surface_detail::normals_and_areas(mesh, options.area_weighted_normals, out);
  if (options.curvature == CurvatureMethod::Jet)
    surface_detail::jet_curvature(mesh, options, out);
  else
    surface_detail::one_ring_curvature(mesh, out);
  return out;
}

void attach_features(Mesh& m, const MeshFeatures& f) {
  m.arrays["Normals"] = f.vertex_normals;
  m.arrays["area"] = f.vertex_area;
  m.arrays["k1"] = f.k1;
  m.arrays["k2"] = f.k2;
  m.arrays["H"] = f.H;
  m.arrays["K"] = f.K;
}

}  // namespace cranio
