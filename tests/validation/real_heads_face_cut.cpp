// Validation on real people's scans (label "validation"): the store's face
// cut is placed by the head's anatomy, so that the same head in poses
// within 10 degrees loses the same area, to within 2 % (docs/atlas.md,
// "Face cut"). Truth needs none: the poses are rigid copies of one scan.
#include <gtest/gtest.h>

#include <cranio/atlas.h>
#include <cranio/core/mesh_info.h>
#include <cranio/pipeline.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "../test_support.h"
#include "real_scans.h"

namespace cranio::test {
namespace {

constexpr int kPoses = 7;  // as it comes, then six within 10 degrees
constexpr double kMaxPoseDeg = 10.0;

struct Spread {
  double area_ratio = 0.0;   // largest removed area over the smallest
  double nasion_mm = 0.0;    // largest distance of a pose's nasion (mapped back) from the unposed one's
  double axis_deg = 0.0;     // largest angle of a pose's posterior axis (mapped back) from the unposed one's
  double removed_mm2 = 0.0;  // the unposed scan's
};

// The store's cut of the scan in kPoses poses about its centre; every pose
// must find the face.
Spread cut_in_poses(const std::string& name, const Mesh& scan, const AtlasOptions& o = {}) {
  const Eigen::Vector3d centre = scan.V.colwise().mean().transpose();
  Spread s;
  double lo = 0.0, hi = 0.0;
  Eigen::Vector3d nasion0 = Eigen::Vector3d::Zero(), axis0 = Eigen::Vector3d::UnitY();
  for (int k = 0; k < kPoses; ++k) {
    const Similarity T =
        k == 0 ? Similarity{} : random_pose(300 + 11 * static_cast<std::uint32_t>(k), kMaxPoseDeg, 20.0, centre);
    const FaceCut cut = store_face_cut(transformed(scan, T), o);
    EXPECT_TRUE(cut.face_found) << name << " pose " << k << ": " << cut.reason;
    if (!cut.face_found) return s;
    const Eigen::Vector3d nasion = T.inverse().apply(cut.nasion);
    const Eigen::Vector3d axis = T.R.transpose() * cut.posterior;
    if (k == 0) {
      nasion0 = nasion;
      axis0 = axis;
      lo = hi = s.removed_mm2 = cut.removed_area_mm2;
    }
    lo = std::min(lo, cut.removed_area_mm2);
    hi = std::max(hi, cut.removed_area_mm2);
    s.nasion_mm = std::max(s.nasion_mm, (nasion - nasion0).norm());
    s.axis_deg = std::max(s.axis_deg, std::acos(std::clamp(axis.dot(axis0), -1.0, 1.0)) * 180.0 / std::numbers::pi);
    const Eigen::Vector3d bridge = T.R.transpose() * (cut.bridge_top - cut.bridge_bottom).normalized();
    std::printf(
        "%s pose %d: removed %.0f of %.0f mm^2, nasion %.2f mm from the unposed, %.1f mm behind a bridge "
        "of %.1f mm at %.1f deg from the scan's +z, axis %.2f deg\n",
        name.c_str(), k, cut.removed_area_mm2, surface_area(scan), (nasion - nasion0).norm(), cut.nasion_depth_mm,
        (cut.bridge_top - cut.bridge_bottom).norm(),
        std::acos(std::clamp(bridge.z(), -1.0, 1.0)) * 180.0 / std::numbers::pi,
        std::acos(std::clamp(axis.dot(axis0), -1.0, 1.0)) * 180.0 / std::numbers::pi);
  }
  s.area_ratio = lo > 0.0 ? hi / lo : 0.0;
  std::printf("face cut | %s | removed %.0f mm^2 | area max/min %.4f | nasion %.2f mm | axis %.2f deg |\n",
              name.c_str(), s.removed_mm2, s.area_ratio, s.nasion_mm, s.axis_deg);
  return s;
}

void expect_stable(const Spread& s, const std::string& name) {
  EXPECT_GT(s.removed_mm2, 0.0) << name;
  EXPECT_LE(s.area_ratio, 1.02) << name << ": the removed area changed with the pose";
}

}  // namespace

// The real MRI head with neck, adult and at an infant's size (the issue's
// finding: a real bust at infant size lost 12,221 to 28,449 mm^2).
TEST(RealHeadFaceCut, MriHeadIsCutTheSameInEveryPose) {
  REQUIRE_SHARED_DATA();
  expect_stable(cut_in_poses("mri_head", mri_skin()), "mri_head");
}

TEST(RealHeadFaceCut, MriHeadAtInfantSizeIsCutTheSameInEveryPose) {
  REQUIRE_SHARED_DATA();
  Mesh small = mri_skin();
  const Eigen::RowVector3d centre = small.V.colwise().mean();
  small.V = ((small.V.rowwise() - centre) * 0.55).rowwise() + centre;
  expect_stable(cut_in_poses("mri_head_infant_size", small), "mri_head_infant_size");
}

// The real CT head (headsq), brought into LPS from its RPI axes.
TEST(RealHeadFaceCut, CtHeadIsCutTheSameInEveryPose) {
  REQUIRE_SHARED_DATA();
  Mesh lps = headsq_skin();
  lps.V = (lps.V * orientation_to_lps("RPI").transpose()).eval();  // a rotation: the faces keep their order
  expect_stable(cut_in_poses("headsq", lps), "headsq");
}

// Generated infant heads with faces, of three shapes: round, long with a
// plagiocephalic shear, and an adult-sized face with noise.
TEST(RealHeadFaceCut, GeneratedHeadsAreCutTheSameInEveryPose) {
  HeadOptions round, sheared, noisy;
  for (HeadOptions* h : {&round, &sheared, &noisy}) h->face = true;
  round.length_mm = 125.0;
  round.width_mm = 115.0;
  sheared.length_mm = 145.0;
  sheared.asymmetry = 0.08;
  noisy.face_scale = 1.3;
  noisy.noise_mm = 0.2;
  noisy.vertices = 40000;
  int k = 0;
  for (const HeadOptions* h : {&round, &sheared, &noisy}) {
    const std::string name = "generated_head_" + std::to_string(++k);
    expect_stable(cut_in_poses(name, infant_head(*h).mesh), name);
  }
  // A strong shear pulls the mirror plane off the face: the face is still
  // cut, in the scan's own sagittal plane.
  HeadOptions strong = sheared;
  strong.asymmetry = 0.15;
  const FaceCut cut = store_face_cut(infant_head(strong).mesh);
  EXPECT_TRUE(cut.face_found) << cut.reason;
  EXPECT_FALSE(cut.in_given_plane);
}

}  // namespace cranio::test
