// Validation on real people's scans (label "validation"): the automatic
// frame on every real input in ../shared/data, in random poses, and the
// calibration of its confidence (docs/comparison.md, "Calibration on real
// scans"). Every input is a real person's except the generated head and
// vault, which are here because their frame is known exactly.
//
// Truth. The generated heads and the bundled template carry their frame
// exactly: the error is the whole rotation's. The real scans carry their
// source's axes (DICOM LPS, the capture's stated axes), but not the
// subject's pitch in them (a head lies tilted in a scanner): their error is
// the larger of the left-right axis's error and the frame's disagreement
// with the unposed scan's, and a frame whose face or crown is more than
// 30 degrees from the source's is wrong outright.
#include <gtest/gtest.h>

#include <cranio/compare.h>
#include <cranio/core/mesh_units.h>
#include <cranio/io/mesh_io.h>
#include <cranio/pipeline.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <random>

#include "../test_support.h"
#include "real_scans.h"

namespace cranio::test {
namespace {

double angle_deg(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}
double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

struct Case {
  std::string name, kind;
  Mesh mesh;                             // in its source's axes, mm
  std::optional<Eigen::Matrix3d> truth;  // source -> LPS, when the source states its axes
  bool pitch_known = false;              // the truth includes the subject's pitch (generated, template)
};

constexpr int kPoses = 7;  // the scan as it comes, then six random poses
// The bundled template and the generated heads carry their frame exactly
// and are posed from any rotation by the AutoFrame tests already: three
// poses here put them in the calibration table.
constexpr int kKnownFramePoses = 3;

const std::vector<Mesh>& references() {
  static const std::vector<Mesh> refs = default_frame_references(HeadOptions{}, FaceCutOptions{});
  return refs;
}

struct Row {
  double error_deg = 0.0;        // by the truth rule above
  double consistency_deg = 0.0;  // from the unposed scan's frame
  std::string confidence;
};

// Runs the frame on the case in kPoses poses and checks the calibration:
// "high" only within 3 degrees, "medium" only within 5.
std::vector<Row> run_case(const Case& c, int poses = kPoses) {
  std::vector<const Mesh*> refs;
  for (const Mesh& r : references()) refs.push_back(&r);
  std::vector<Row> rows;
  Eigen::Matrix3d first = Eigen::Matrix3d::Identity();
  for (int k = 0; k < poses; ++k) {
    const Similarity T =
        k == 0 ? Similarity{}
               : random_pose(900 + 17 * static_cast<std::uint32_t>(k), 180.0, 60.0, Eigen::Vector3d::Zero());
    const auto t0 = std::chrono::steady_clock::now();
    const FrameEstimate e = estimate_head_frame(transformed(c.mesh, T), refs);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Eigen::Matrix3d source_to_lps = e.to_lps.R * T.R;
    if (k == 0) first = source_to_lps;
    Row r;
    r.confidence = e.confidence;
    r.consistency_deg = angle_deg(source_to_lps * first.transpose());
    double lateral = 0.0, anterior = 0.0, superior = 0.0, whole = 0.0;
    if (c.truth) {
      const Eigen::Matrix3d& G = *c.truth;
      whole = angle_deg(source_to_lps * G.transpose());
      lateral =
          angle_deg(source_to_lps.transpose() * Eigen::Vector3d::UnitX(), G.transpose() * Eigen::Vector3d::UnitX());
      anterior =
          angle_deg(source_to_lps.transpose() * Eigen::Vector3d::UnitY(), G.transpose() * Eigen::Vector3d::UnitY());
      superior =
          angle_deg(source_to_lps.transpose() * Eigen::Vector3d::UnitZ(), G.transpose() * Eigen::Vector3d::UnitZ());
      r.error_deg = c.pitch_known                          ? whole
                    : (anterior > 30.0 || superior > 30.0) ? whole
                                                           : std::max(lateral, r.consistency_deg);
    } else {
      r.error_deg = r.consistency_deg;
    }
    std::printf(
        "%s pose %d: error %.1f deg (whole %.1f, lateral %.1f, from the unposed %.1f), %s; reference %d, "
        "fit %.2f mm, margin %.3f; anatomy: plane %.2f mm x%.1f, nose %s (%.2f, x%.2f), dorsum %.2f, "
        "agrees %s%s; %.1f s\n",
        c.name.c_str(), k, r.error_deg, whole, lateral, r.consistency_deg, e.confidence.c_str(), e.reference,
        e.fit_median_mm, e.margin, e.anatomy.symmetry_rms_mm, e.anatomy.symmetry_contrast,
        e.anatomy.nose_found ? "found" : "not found", e.anatomy.nose_prominence, e.anatomy.nose_isolation,
        e.anatomy.dorsum_contrast, e.anatomy.agrees ? "yes" : "no",
        e.anatomy.overruled_fit ? ", the best fit overruled" : "", s);
    if (e.confidence == "high") {
      EXPECT_LE(r.error_deg, 3.0) << c.name << " pose " << k << ": high but wrong";
    }
    if (e.confidence == "medium") {
      EXPECT_LE(r.error_deg, 5.0) << c.name << " pose " << k << ": medium but wrong";
    }
    rows.push_back(r);
  }
  // One line per case for the calibration table in docs/comparison.md.
  std::map<std::string, std::pair<int, int>> by;  // confidence -> (poses, right within 5 degrees)
  for (const Row& r : rows) {
    auto& [n, right] = by[r.confidence];
    ++n;
    if (r.error_deg <= 5.0) ++right;
  }
  std::printf("calibration | %s | %s |", c.name.c_str(), c.kind.c_str());
  for (const char* level : {"high", "medium", "low"})
    std::printf(" %s %d/%d |", level, by[level].second, by[level].first);
  std::printf("\n");
  return rows;
}

int count_right(const std::vector<Row>& rows) {
  return static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.error_deg <= 5.0; }));
}

}  // namespace

// A complete head with face, ears, chin and neck, from a real T1 MRI (the
// header's LPS; the fiducial on the left temple is on the header's left).
// The header's left must come out as the patient's left.
TEST(RealHeadFrame, MriHeadWithNeck) {
  REQUIRE_SHARED_DATA();
  const Case c{"mri_head", "complete head with neck, adult", mri_skin(), Eigen::Matrix3d::Identity(), false};
  EXPECT_EQ(count_right(run_case(c)), kPoses);
}

// The same head's front only: a face capture of a real person.
TEST(RealHeadFrame, MriFaceCapture) {
  REQUIRE_SHARED_DATA();
  const Mesh skin = mri_skin();
  const double front = skin.V.col(1).minCoeff(), back = skin.V.col(1).maxCoeff();
  const Mesh face = crop_by_plane(skin, Eigen::Vector3d(0, front + 0.4 * (back - front), 0), Eigen::Vector3d(0, -1, 0));
  const Case c{"mri_face", "face capture, adult", face, Eigen::Matrix3d::Identity(), false};
  run_case(c);
}

// The same head at an infant's size (0.55 times).
TEST(RealHeadFrame, MriHeadAtInfantSize) {
  REQUIRE_SHARED_DATA();
  Mesh small = mri_skin();
  const Eigen::RowVector3d centre = small.V.colwise().mean();
  small.V = ((small.V.rowwise() - centre) * 0.55).rowwise() + centre;
  const Case c{"mri_head_infant_size", "complete head with neck, infant size", small, Eigen::Matrix3d::Identity(),
               false};
  // The nose's probe radii scale with the head: with adult radii in mm
  // this head came back reversed.
  EXPECT_EQ(count_right(run_case(c)), kPoses);
}

// The real adult CT head and neck (headsq): face to -y, crown to -z in its
// own axes, as VTK's example shows it.
TEST(RealHeadFrame, CtHead) {
  REQUIRE_SHARED_DATA();
  const Case c{"headsq", "CT head and neck, adult", headsq_skin(), orientation_to_lps("RPI"), false};
  const std::vector<Row> rows = run_case(c);
  // Measured: right, medium and within 0.1 degrees of the unposed frame in
  // every pose.
  EXPECT_EQ(count_right(rows), kPoses);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_NE(rows[k].confidence, "low") << "pose " << k;
    EXPECT_EQ(rows[k].confidence, rows[0].confidence) << "pose " << k;
    EXPECT_LE(rows[k].consistency_deg, 1.0) << "pose " << k;
  }
}

// Colin27: a complete adult head from MRI, in MNI space (read as LPS). The
// MNI box clips the nose tip and the chin.
TEST(RealHeadFrame, Colin27Head) {
  REQUIRE_SHARED_DATA();
  const Case c{"colin27", "complete head, adult, clipped face", colin27_skin(), Eigen::Matrix3d::Identity(), false};
  run_case(c);
}

// VTK's coarse head MRI (4 mm voxels): its axes are not stated, so the
// frames must agree across poses, or say low.
TEST(RealHeadFrame, CoarseMriHead) {
  REQUIRE_SHARED_DATA();
  const Case c{"vtk_headmr", "complete head, adult, 4 mm MRI", headmr_skin(), std::nullopt, false};
  run_case(c);
}

// The DI3D composite face (face toward +z, y up: x is the subject's left).
TEST(RealHeadFrame, StereophotogrammetryFace) {
  REQUIRE_SHARED_DATA();
  const Case c{"composite_face", "face capture, adult", composite_face(), orientation_to_lps("LSA"), false};
  const std::vector<Row> rows = run_case(c);
  EXPECT_GE(count_right(rows), kPoses - 1);
}

// The laser face scan, in metres; its axes are not stated: the frames must
// agree across poses, or say low.
TEST(RealHeadFrame, LaserFaceInMetres) {
  REQUIRE_SHARED_DATA();
  const Case c{"laser_face", "face capture, adult, metres", laser_face_mm(), std::nullopt, false};
  run_case(c);
}

// The bundled infant template: a real infant vault cut at the brow, in RAS.
TEST(RealHeadFrame, InfantTemplateVault) {
  REQUIRE_SHARED_DATA();
  const Mesh m = read_mesh(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp");
  const Case c{"infant_template", "vault only, infant", m, orientation_to_lps("RAS"), true};
  const std::vector<Row> rows = run_case(c, kKnownFramePoses);
  EXPECT_EQ(count_right(rows), kKnownFramePoses);
}

// Generated: a head with a face and a vault cut at the brow, in LPS.
TEST(RealHeadFrame, GeneratedHeadAndVault) {
  HeadOptions h;
  h.face = true;
  h.seed = 7;
  h.length_mm = 140.0;
  h.width_mm = 112.0;
  const Mesh head = infant_head(h).mesh;
  const std::vector<Row> a =
      run_case({"generated_head", "complete head, infant", head, Eigen::Matrix3d::Identity(), true}, kKnownFramePoses);
  EXPECT_EQ(count_right(a), kKnownFramePoses);
  const std::vector<Row> b =
      run_case({"generated_vault", "vault only, infant", face_cut(head).mesh, Eigen::Matrix3d::Identity(), true},
               kKnownFramePoses);
  EXPECT_EQ(count_right(b), kKnownFramePoses);
}

}  // namespace cranio::test
