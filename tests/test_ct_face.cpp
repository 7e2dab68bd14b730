// CT -> outer skin on a phantom with a face: the chain must keep
// what is outer skin however deep it lies (the concha, the orbits, the sides
// of the nose) and drop what is inside (the ear canals, the nostrils'
// channels and the airway), against the phantom's skin mesh. The automatic
// frame must then find the CT surface's orientation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <cranio/compare.h>
#include <cranio/pipeline.h>

#include <Eigen/Geometry>
#include <numbers>

#include "ct_cases.h"
#include "registration_cases.h"
#include "test_support.h"

namespace cranio::test {
namespace {

const Landmark& named(const std::vector<Landmark>& set, const std::string& name) {
  const auto it = std::find_if(set.begin(), set.end(), [&](const Landmark& l) { return l.name == name; });
  EXPECT_NE(it, set.end()) << name;
  return *it;
}

// The phantom's value at the voxel nearest an LPS point.
double hu_at(const Volume& v, const Eigen::Vector3d& p) {
  const Eigen::Vector3d g = (v.direction.transpose() * (p - v.origin)).cwiseQuotient(v.spacing);
  return v.voxels[v.index(static_cast<int>(std::lround(g[0])), static_cast<int>(std::lround(g[1])),
                          static_cast<int>(std::lround(g[2])))];
}

// Share of the truth skin's vertices within `radius_mm` of `centre` (and
// farther than `exclude_mm` from every opening) that the extracted surface
// reaches within `tolerance_mm`.
double covered_share(const Mesh& truth, const SurfaceDistance& to_surface, const Eigen::Vector3d& centre,
                     double radius_mm, const std::vector<Landmark>& openings, double exclude_mm, double tolerance_mm,
                     int& counted) {
  int near = 0, reached = 0;
  for (Eigen::Index v = 0; v < truth.V.rows(); ++v) {
    const Eigen::Vector3d p = truth.V.row(v).transpose();
    if ((p - centre).norm() > radius_mm) continue;
    bool by_opening = false;
    for (const Landmark& o : openings) by_opening = by_opening || (p - o.position).norm() < exclude_mm;
    if (by_opening) continue;
    ++near;
    if (to_surface(p) <= tolerance_mm) ++reached;
  }
  counted = near;
  return near == 0 ? 0.0 : static_cast<double>(reached) / near;
}

TEST(CtFace, TheOuterSkinKeepsConchaOrbitsAndNoseAndDropsCanalsAndAirway) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.face = true;
  const CtPhantom p = ct_phantom(o);
  ASSERT_TRUE(p.truth.skin);
  // The cavities are there: air 8 mm down each ear canal (medial) and each
  // nostril's channel (towards the head's origin).
  for (const Landmark& l : p.truth.openings) {
    const bool ear = l.name.rfind("concha", 0) == 0;
    const Eigen::Vector3d probe =
        ear ? Eigen::Vector3d(l.position.x() - std::copysign(8.0, l.position.x()), l.position.y(), l.position.z())
            : Eigen::Vector3d(l.position - 8.0 * l.position.normalized());
    EXPECT_LT(hu_at(p.hu, probe), -800.0) << l.name;
    EXPECT_LT(p.truth.skin_signed_distance(probe), -3.0) << l.name;
  }
  write_dicom_series(p.hu, (dir / "ct").string());
  const CtRun r = run_ct_pipeline((dir / "ct").string());
  const Mesh& m = r.surface.mesh;
  const MeshInfo info = mesh_info(m);
  std::printf("outer shell: %lld faces rejected, %lld readmitted; %lld boundary edges left (the openings)\n",
              r.surface.outer_shell.faces_rejected, r.surface.outer_shell.faces_readmitted,
              static_cast<long long>(info.boundary_edges));
  EXPECT_EQ(info.components, 1);
  EXPECT_EQ(info.non_manifold_edges, 0);

  // Extracted -> truth: on the skin, and nothing deep inside it.
  const Eigen::VectorXd area = face_areas(m);
  std::vector<double> d(static_cast<std::size_t>(m.V.rows()));
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) d[static_cast<std::size_t>(v)] = p.truth.skin_distance(m.V.row(v));
  std::vector<double> sorted = d;
  std::sort(sorted.begin(), sorted.end());
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
  const double p99 = sorted[static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size()))];
  double inside_area = 0.0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose() / 3.0;
    if (p.truth.skin_signed_distance(c) < -2.0) inside_area += area(f);
  }
  std::printf(
      "face phantom surface: %lld vertices, mean |d| %.3f mm, p99 %.3f mm, area > 2 mm inside %.1f mm^2 "
      "(%.3f %%)\n",
      static_cast<long long>(m.V.rows()), mean, p99, inside_area, 100.0 * inside_area / area.sum());
  EXPECT_LE(mean, 0.3);
  EXPECT_LE(p99, 1.0);
  EXPECT_LE(inside_area / area.sum(), 0.002);

  // Truth -> extracted: the deep outer parts are all there. The openings'
  // mouths (canal and nostril radius plus 2 mm) are not skin in the CT.
  const SurfaceDistance to_surface(m);
  const std::vector<Landmark>& lm = p.truth.landmarks;
  const std::vector<Landmark>& openings = p.truth.openings;
  struct Region {
    const char* name;
    Eigen::Vector3d centre;
    double radius_mm;
  };
  const Region regions[] = {
      {"concha left", named(openings, "concha_left").position, 9.0},
      {"concha right", named(openings, "concha_right").position, 9.0},
      {"orbit left", named(lm, "orbitale_left").position, 10.0},
      {"orbit right", named(lm, "orbitale_right").position, 10.0},
      {"nose", named(lm, "pronasale").position, 10.0},
      {"below the nose", named(lm, "subnasale").position, 8.0},
  };
  for (const Region& g : regions) {
    int counted = 0;
    const double share = covered_share(*p.truth.skin, to_surface, g.centre, g.radius_mm, openings, 5.0, 1.0, counted);
    std::printf("  %-15s %5d truth vertices, %.1f %% within 1 mm of the surface\n", g.name, counted, 100.0 * share);
    EXPECT_GT(counted, 50) << g.name;
    EXPECT_GE(share, 0.98) << g.name;
  }

  // The automatic frame on this CT surface (a long neck, open ear canals
  // and nostrils, another mesher), turned 150 degrees about an oblique axis.
  Similarity T;
  T.R = Eigen::AngleAxisd(150.0 * std::numbers::pi / 180.0, Eigen::Vector3d(0.3, -0.8, 0.5).normalized())
            .toRotationMatrix();
  T.t = Eigen::Vector3d(40.0, -25.0, 70.0);
  const std::vector<Mesh> refs = default_frame_references(HeadOptions{}, FaceCutOptions{});
  const FrameEstimate e = estimate_head_frame(transformed(m, T), {&refs[0], &refs[1], &refs[2]});
  const double error_deg = rotation_error_deg(T.R.transpose(), e.to_lps.R);  // the angle of to_lps.R * T.R
  std::printf("automatic frame: error %.2f deg, confidence %s, margin %.3f\n", error_deg, e.confidence.c_str(),
              e.margin);
  EXPECT_LE(error_deg, 1.0);  // docs/comparison.md: 0.76 deg
  EXPECT_EQ(e.confidence, "high");
}

}  // namespace
}  // namespace cranio::test
