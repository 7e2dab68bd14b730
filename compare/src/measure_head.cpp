// The measures of one head surface: its indices and flatness scores, as
// the comparison reports them for each scan and the atlas keeps them for
// each member.
#include <cranio/compare.h>
#include <cranio/core/mesh_info.h>

#include <chrono>
#include <limits>

namespace cranio {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

HeadMeasures measure_head(const Mesh& head, const MeshFeatures& features, const CompareOptions& o) {
  HeadMeasures m;
  auto t0 = std::chrono::steady_clock::now();
  m.indices = head_indices(head, o.indices);
  m.indices_seconds = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  m.thesis_scores =
      flatness_scores(features.vertex_normals, features.H, features.vertex_area, o.histogram, o.curvature);
  m.scores = m.thesis_scores;
  if (o.flatness_measure == FlatnessMeasure::SectorVolume) {
    // Sector volumes are shares of the whole head's volume: a partial scan
    // (no closed section) has no whole. The histogram scores need no
    // closed surface and stay, under thesis_scores.
    if (!m.indices.unavailable.contains("cephalic_index")) {
      m.scores = sector_scores(head, o.sectors, o.histogram);
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      m.scores.LAFS = m.scores.RAFS = m.scores.LPFS = m.scores.RPFS = m.scores.AS = m.scores.PAS = nan;
      m.indices.unavailable["flatness"] =
          "the sector-volume flatness needs a closed head (no closed cross-section); the thesis 3.14 histogram "
          "scores are given";
    }
  }
  m.scores_seconds = seconds_since(t0);
  return m;
}

HeadMeasures measure_head(const Mesh& lps, const CompareOptions& o) {
  require_head_in_mm(lps, "member");
  const Mesh m = decimate_mesh(lps, o.decimation);  // as compare_surfaces decimates its scans
  Mesh head = transformed(m, lps_to_head(m.V.colwise().mean()));
  head.frame = Frame::Head;
  return measure_head(head, compute_features(head, o.features), o);
}

}  // namespace cranio
