// The surface chain of thesis section 4.2, timed stage by stage:
// iso-surface -> cleanup -> outer shell -> smoothing -> decimation -> cleanup.
// Cleanup runs before the outer shell so that ray casting sees one
// consistently oriented manifold, and again at the end because decimation
// may pinch vertices.
#include <cranio/core/error.h>
#include <cranio/surface.h>
#include <chrono>

namespace cranio {

HeadSurface extract_head_surface(const Volume& volume, const std::vector<std::uint8_t>& mask, double lower_threshold,
                                 const HeadSurfaceOptions& o) {
  HeadSurface out;
  auto t0 = std::chrono::steady_clock::now();
  long long faces = 0;
  auto stage = [&](const char* name, const Mesh& m) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long long now = m.F.rows();
    out.stages.push_back({name, now, out.stages.empty() ? 0 : faces - now, s});
    faces = now;
    t0 = std::chrono::steady_clock::now();
  };
  out.iso_value = o.iso.source == IsoSource::Mask ? 0.5 : lower_threshold + o.iso.iso_offset;
  Mesh m = iso_surface(volume, mask, out.iso_value, o.iso);
  stage("iso_surface", m);
  if (m.F.rows() == 0)
    throw ComputationError("the iso-surface is empty", ErrorContext("", "", "[iso_surface]"),
                           "check the thresholds against the volume's value range");
  m = cleanup_mesh(m, o.cleanup, &out.cleanup);
  orient_outward(m);
  stage("cleanup", m);
  m = outer_shell(m, o.outer_shell, &out.outer_shell);
  stage("outer_shell", m);
  m = smooth_mesh(m, o.smoothing);
  stage("smoothing", m);
  m = decimate_mesh(m, o.decimation);
  stage("decimation", m);
  CleanupReport final_report;
  m = cleanup_mesh(m, o.cleanup, &final_report);
  orient_outward(m);
  stage("final_cleanup", m);
  out.cleanup.degenerate_faces_removed += final_report.degenerate_faces_removed;
  out.cleanup.non_manifold_vertices_split += final_report.non_manifold_vertices_split;
  out.cleanup.non_manifold_faces_removed += final_report.non_manifold_faces_removed;
  out.cleanup.components_removed += final_report.components_removed;
  out.cleanup.component_faces_removed += final_report.component_faces_removed;
  out.cleanup.isolated_vertices_removed += final_report.isolated_vertices_removed;
  m.frame = Frame::Lps;
  out.mesh = std::move(m);
  return out;
}

}  // namespace cranio
