// --input-frame auto on heads the generator's reference does not match
// exactly: heads with a face and neck in other sizes and
// proportions, partial scans (the face and the front of the head), an open
// base, shoulders and a hair cap, and the bundled infant template (a real vault cut at the brow);
// rotated by up to 180 degrees about random axes. Also the face cut that
// stored surfaces get, and that gives the vault reference.
#include <gtest/gtest.h>

#include <cranio/compare.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "ct_cases.h"
#include "registration_cases.h"
#include "test_support.h"

namespace cranio::test {
namespace {

double angle_deg(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// A rotation of up to max_deg about a uniform random axis, and a shift.
Similarity pose(std::uint32_t seed, double max_deg) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d axis(n(rng), n(rng), n(rng));
  Similarity T;
  T.R = Eigen::AngleAxisd(max_deg * u(rng) * std::numbers::pi / 180.0, axis.normalized()).toRotationMatrix();
  T.t = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 60.0;
  return T;
}

const std::vector<Mesh>& references() {
  static const std::vector<Mesh> refs = default_frame_references(HeadOptions{}, FaceCutOptions{});
  return refs;
}

struct Outcome {
  double error_deg;
  FrameEstimate e;
  double seconds;
};

// The scan is `lps` moved by T; the estimate should undo T's rotation.
Outcome run(const Mesh& lps, const Similarity& T, const AutoFrameOptions& options = {}) {
  std::vector<const Mesh*> refs;
  for (const Mesh& r : references()) refs.push_back(&r);
  const auto t0 = std::chrono::steady_clock::now();
  const FrameEstimate e = estimate_head_frame(transformed(lps, T), refs, options);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {angle_deg(e.to_lps.R * T.R), e, s};
}

void print(const char* what, int i, const Outcome& o) {
  std::printf(
      "%s %d: error %.2f deg, %s (reference %d, fit %.2f mm, overlap scan %.2f ref %.2f, margin %.3f vs %.0f deg, "
      "symmetry %.1f deg), %.1f s\n",
      what, i, o.error_deg, o.e.confidence.c_str(), o.e.reference, o.e.fit_median_mm, o.e.scan_overlap,
      o.e.reference_overlap, o.e.margin, o.e.alternative_deg, o.e.symmetry_correction_deg, o.seconds);
}

// The scan comes back from poses first..last (up to 180 degrees) within
// max_deg, with high confidence.
void expect_comes_back(const Mesh& head, const char* what, std::uint32_t first, std::uint32_t last, double max_deg) {
  for (std::uint32_t seed = first; seed <= last; ++seed) {
    const Outcome o = run(head, pose(seed, 180.0));
    print(what, static_cast<int>(seed), o);
    EXPECT_LE(o.error_deg, max_deg) << seed;
    EXPECT_EQ(o.e.confidence, "high") << seed;
  }
}

TEST(AutoFrame, AHeadWithAFaceComesBackFromAnyRotation) {
  int i = 0;
  for (std::uint32_t seed = 1; seed <= 6; ++seed, ++i) {
    const Mesh head = infant_head(face_head(static_cast<int>(seed))).mesh;
    const Outcome o = run(head, pose(seed, 180.0));
    print("face head", i, o);
    EXPECT_LE(o.error_deg, 0.5) << seed;  // docs/comparison.md: 0.17-0.32 deg
    EXPECT_EQ(o.e.confidence, "high") << seed;
  }
}

TEST(AutoFrame, AHeadAlreadyInLpsStaysThere) {
  const Mesh head = infant_head(face_head(2)).mesh;
  const Outcome o = run(head, Similarity{});
  print("face head in LPS", 0, o);
  EXPECT_LE(o.error_deg, 0.5);  // 0.21 deg
  EXPECT_EQ(o.e.confidence, "high");
}

// What the frame is mostly for: a head with deformational plagiocephaly
// (flattened 8 mm at the right back). The mirror of its back does not lie
// on it, and the mid-sagittal plane fitted from the mirror must not follow
// the flattening: the frame would then read part of the flattening as yaw.
TEST(AutoFrame, AFlattenedBackDoesNotTurnTheMidSagittalPlane) {
  HeadOptions h = face_head(2);
  h.flatten_region = "right_posterior";
  h.flatten_depth_mm = 8.0;
  expect_comes_back(infant_head(h).mesh, "flattened back", 61, 63, 0.5);  // 0.31-0.32 deg
}

// Adult proportions: a larger head, a relatively taller face and a longer
// neck, open at the base, with holes.
TEST(AutoFrame, AnAdultHeadOpenAtTheBase) {
  HeadOptions a;
  a.face = true;
  a.face_scale = 1.3;
  a.length_mm = 195.0;
  a.width_mm = 152.0;
  a.height_mm = 170.0;
  a.neck_length_mm = 60.0;
  a.open_base = true;
  a.holes = 3;
  a.noise_mm = 0.5;
  a.vertices = 15000;
  expect_comes_back(infant_head(a).mesh, "adult head", 11, 14, 1.0);  // 0.69 deg
}

// What a head scan also catches: shoulders below the neck (a separate
// ellipsoid, 190 x 90 x 60 mm, about as much surface as the head) and a
// hair cap (the vault pushed out by up to 5 mm towards the vertex, 1 mm
// rough). The first estimate, on the whole scan, fits the vault reference
// reversed with a third of the scan on it; the second, on the part within
// 1.6 reference RMS radii of where that reference was fitted, finds the
// head with its face.
TEST(AutoFrame, AHeadWithShouldersAndAHairCapComesBack) {
  Mesh head = infant_head(face_head(4)).mesh;
  const double top = head.V.col(2).maxCoeff(), bottom = head.V.col(2).minCoeff();
  std::mt19937 rng(4);
  std::normal_distribution<double> rough(0.0, 1.0);
  for (Eigen::Index i = 0; i < head.V.rows(); ++i) {
    const double z = head.V(i, 2);
    if (z <= 0.25 * top) continue;
    const Eigen::Vector3d u = head.V.row(i).normalized().transpose();
    head.V.row(i) += ((5.0 * (z - 0.25 * top) / (0.75 * top) + std::abs(rough(rng))) * u).transpose();
  }
  const Mesh shoulders = ellipsoid(Eigen::Vector3d(95.0, 45.0, 30.0), 30).mesh;
  const Eigen::Index nv = head.V.rows(), nf = head.F.rows();
  head.V.conservativeResize(nv + shoulders.V.rows(), 3);
  head.F.conservativeResize(nf + shoulders.F.rows(), 3);
  head.V.bottomRows(shoulders.V.rows()) = shoulders.V.rowwise() + Eigen::RowVector3d(0.0, 15.0, bottom - 20.0);
  head.F.bottomRows(shoulders.F.rows()) = shoulders.F.array() + static_cast<int>(nv);
  const double head_share = static_cast<double>(nv) / static_cast<double>(head.V.rows());
  for (std::uint32_t seed = 51; seed <= 53; ++seed) {
    const Outcome o = run(head, pose(seed, 180.0));
    print("shoulders and hair", static_cast<int>(seed), o);
    std::printf("  estimated on %.2f of the vertices (the head is %.2f)\n", o.e.head_share, head_share);
    EXPECT_LE(o.error_deg, 1.0) << seed;  // 0.52-0.60 deg
    EXPECT_EQ(o.e.confidence, "high") << seed;
    EXPECT_LT(o.e.head_share, 0.5 * (1.0 + head_share)) << seed;  // most of the shoulders left out
  }
  // The first estimate alone (no second pass; it can come out reversed from
  // these poses) is not "high", so that compare would
  // stop (exit 3). Wrong starts refined point to
  // surface shrank this scan onto a patch of a reference (scale near 0,
  // every scan point on it); those poses are dropped.
  AutoFrameOptions first_only;
  first_only.head_crop_below = 0.0;
  const Outcome o = run(head, pose(51, 180.0), first_only);
  print("shoulders and hair, whole scan only", 51, o);
  EXPECT_NE(o.e.confidence, "high");
  EXPECT_EQ(o.e.head_share, 1.0);
  EXPECT_GE(o.e.implausible_poses, 1);
  EXPECT_GT(o.e.fit_median_mm, 0.5);
}

// A 3dMD-like partial scan: the face and the front of the head only.
TEST(AutoFrame, APartialScanOfTheFaceAndForehead) {
  const Mesh head = infant_head(face_head(3)).mesh;
  const Mesh front = crop_by_plane(head, Eigen::Vector3d(0, 10, 0), Eigen::Vector3d(0, -1, 0));
  expect_comes_back(front, "face and front", 21, 24, 0.5);  // 0.34-0.35 deg
}

// The bundled template: a real infant vault cut at the brow, open at the
// base, in RAS (turned into LPS here).
TEST(AutoFrame, TheBundledTemplateFromAnyRotation) {
  if (!has_shared_data()) GTEST_SKIP() << "SKIPPED: ../shared/data missing, the template is not tested";
  Mesh t = read_mesh(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp");
  t.V.col(0) *= -1.0;
  t.V.col(1) *= -1.0;
  const Outcome in_lps = run(t, Similarity{});
  print("template in LPS", 0, in_lps);
  EXPECT_LE(in_lps.error_deg, 0.2);  // 0.03 deg
  for (std::uint32_t seed = 31; seed <= 34; ++seed) {
    const Outcome o = run(t, pose(seed, 180.0));
    print("template", static_cast<int>(seed), o);
    EXPECT_LE(o.error_deg, 0.2) << seed;
    EXPECT_EQ(o.e.confidence, "high") << seed;
  }
}

// A vault alone, as stored surfaces are: a generated head with a face in
// other proportions, cut below the brow (face_cut), then rotated. It comes
// back against the face-less reference, and its confidence is never low.
TEST(AutoFrame, AVaultCutBelowTheBrow) {
  HeadOptions h = face_head(5);
  h.egg = 0.03;
  const Mesh vault = face_cut(infant_head(h).mesh).mesh;
  for (std::uint32_t seed = 41; seed <= 44; ++seed) {
    const Outcome o = run(vault, pose(seed, 180.0));
    print("vault", static_cast<int>(seed), o);
    EXPECT_LE(o.error_deg, 3.0) << seed;  // 2.14 deg: within what "high" promises
    EXPECT_NE(o.e.confidence, "low") << seed;
  }
}

// The face cut: the generated head's nasion is found, the face below it
// goes (nose tip, chin, orbitale more than 5 mm from what is left), the
// vault stays; heads without a face are left whole.
TEST(FaceCut, RemovesTheFaceBelowTheBrowAndKeepsTheVault) {
  const HeadResult h = infant_head(face_head(2));
  const FaceCut cut = face_cut(h.clean);
  ASSERT_TRUE(cut.face_found);
  auto landmark = [&](const std::string& name) {
    for (const Landmark& l : h.landmarks)
      if (l.name == name) return l.position;
    ADD_FAILURE() << name;
    return Eigen::Vector3d(Eigen::Vector3d::Zero());
  };
  std::printf("face cut: nasion found %.2f mm from the generator's, %.0f mm^2 removed of %.0f\n",
              (cut.nasion - landmark("nasion")).norm(), cut.removed_area_mm2, surface_area(h.clean));
  EXPECT_LT((cut.nasion - landmark("nasion")).norm(), 4.0);
  auto distance_to_cut = [&](const Eigen::Vector3d& p) {
    return std::sqrt((cut.mesh.V.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff());
  };
  for (const char* gone : {"pronasale", "subnasale", "gnathion", "orbitale_left", "orbitale_right"})
    EXPECT_GT(distance_to_cut(landmark(gone)), 5.0) << gone;
  EXPECT_NEAR(cut.mesh.V.col(2).maxCoeff(), h.clean.V.col(2).maxCoeff(), 1e-9);  // the vertex stays
  EXPECT_GT(cut.mesh.V.col(1).maxCoeff(), h.clean.V.col(1).maxCoeff() - 1e-9);   // and the occiput
  // No face: the faceless head and a sphere come back whole.
  const Mesh faceless = infant_head(HeadOptions{}).clean;
  EXPECT_FALSE(face_cut(faceless).face_found);
  EXPECT_EQ(face_cut(faceless).mesh.F.rows(), faceless.F.rows());
  EXPECT_FALSE(face_cut(icosphere(70.0, 20).mesh).face_found);
}

}  // namespace
}  // namespace cranio::test
