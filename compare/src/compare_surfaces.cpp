// The comparison pipeline of thesis chapter 3 (Figure 3.1): registration,
// local features, their comparison.
#include <cranio/compare.h>
#include <cranio/core/error.h>
#include <cranio/core/mesh_info.h>
#include <cranio/core/stopwatch.h>

#include <chrono>

namespace cranio {
namespace {
void check_surface(const Mesh& m, const std::string& role) {
  require_head_in_mm(m, role);
  // Curvature, normals and the correspondence need a 2-manifold surface.
  const MeshInfo info = mesh_info(m);
  if (info.non_manifold_edges > 0)
    throw InputError("surface has " + std::to_string(info.non_manifold_edges) + " non-manifold edges",
                     {{}, {}, {}, role}, "repair the mesh (edges shared by three or more faces) before comparing");
}

// Registration moves b onto a: its "moving" set is b, its "fixed" set a.
RegistrationResult register_b_onto_a(const Mesh& a, const Mesh& b, const CpdOptions& options) {
  try {
    return register_cpd(b.V, a.V, options);
  } catch (const InputError& e) {
    ErrorContext c = e.context();
    if (c.role == "moving") c.role = "b";
    if (c.role == "fixed") c.role = "a";
    throw InputError(e.problem(), c, e.hint());
  }
}

}  // namespace

Comparison compare_surfaces(const Mesh& a_in, const Mesh& b_in, const CompareOptions& o) {
  check_surface(a_in, "a");
  check_surface(b_in, "b");
  Stopwatch lap;
  const Mesh a = decimate_mesh(a_in, o.decimation);  // unchanged without a target
  const Mesh b = decimate_mesh(b_in, o.decimation);
  Comparison c;
  c.seconds.decimation = lap();
  // b moves onto a: the correspondence then gives a partner in b for every
  // vertex of a, which is what formula 3.12 needs.
  c.registration = register_b_onto_a(a, b, o.registration);
  c.seconds.registration = lap();
  c.registration = refine_registration(std::move(c.registration), a, o.refine, o.registration);
  c.quality = registration_quality(a, c.registration, o.quality);
  c.seconds.refine = lap();
  Mesh b_moved = b;
  b_moved.V = c.registration.moved;
  const Similarity to_head = lps_to_head(a.V.colwise().mean());
  c.a_head = transformed(a, to_head);
  c.b_head = transformed(b_moved, to_head);
  c.a_head.frame = c.b_head.frame = Frame::Head;
  c.a_features = compute_features(c.a_head, o.features);
  c.b_features = compute_features(c.b_head, o.features);
  c.seconds.features = lap();
  c.dc = curvature_differences(c.a_features, c.b_features, c.registration.correspondence, o.curvature);
  c.changed = changed_area(c.dc, c.a_features, o.curvature);
  c.seconds.differences = lap();
  for (auto [head, features, indices, scores, thesis] :
       {std::tuple{&c.a_head, &c.a_features, &c.a_indices, &c.a_scores, &c.a_thesis_scores},
        std::tuple{&c.b_head, &c.b_features, &c.b_indices, &c.b_scores, &c.b_thesis_scores}}) {
    HeadMeasures m = measure_head(*head, *features, o);
    *indices = std::move(m.indices);
    *scores = std::move(m.scores);
    *thesis = std::move(m.thesis_scores);
    c.seconds.indices += m.indices_seconds;
    c.seconds.scores += m.scores_seconds;
  }
  (void)lap();
  return c;
}

}  // namespace cranio
