// Landmark frames: the readers agree on every format,
// the frame is exact on synthetic landmarks in any pose, it is built from
// the bundled template's own landmark files, and bad landmark sets are
// refused with the reason; --input-frame landmarks:FILE end to end.
#include <gtest/gtest.h>

#include <cranio/compare.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "test_support.h"

namespace cranio::test {
namespace {

// An infant-sized landmark set in LPS (mm), symmetric about x = 0, with the
// Frankfurt plane at z = 0 and the ears on the x axis.
LandmarkSet lps_landmarks() {
  LandmarkSet s;
  s.points = {{"TRAGION_LEFT", {62, 0, 0}},  {"Tragion_Right", {-62, 0, 0}},  {"orbitale left", {30, -70, 0}},
              {"Orbitale R", {-30, -70, 0}}, {"Nasion", {0, -80, 18}},        {"Subnasale", {0, -78, -22}},
              {"Glabella", {0, -82, 28}},    {"Opisthocranion", {0, 75, 35}}, {"EuryonL", {68, 5, 40}},
              {"EuryonR", {-68, 5, 40}}};
  return s;
}

Similarity random_pose(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  Similarity T;
  T.R = Eigen::AngleAxisd(std::numbers::pi * std::abs(u(rng)), axis.normalized()).toRotationMatrix();
  T.t = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 200.0;
  return T;
}

LandmarkSet moved(LandmarkSet s, const Similarity& T) {
  for (auto& l : s.points) l.position = T.apply(l.position);
  return s;
}

double angle_deg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  const double c = ((A.transpose() * B).trace() - 1.0) / 2.0;
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

TEST(LandmarkFrame, ExactOnSyntheticLandmarksInAnyPose) {
  const LandmarkSet lps = lps_landmarks();
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Similarity T = random_pose(seed);
    const LandmarkFrame f = landmark_head_frame(moved(lps, T), nullptr);
    EXPECT_EQ(f.definition, "frankfurt");
    for (const auto& l : lps.points) {
      const Eigen::Vector3d back = f.to_lps.apply(T.apply(l.position));
      EXPECT_LT((back - l.position).norm(), 1e-9) << l.name << " seed " << seed;
    }
    EXPECT_NEAR(f.to_lps.R.determinant(), 1.0, 1e-12);
  }
}

TEST(LandmarkFrame, HeadLengthLineWithoutOrbitale) {
  LandmarkSet s = lps_landmarks();
  std::erase_if(s.points, [](const Landmark& l) { return normalised_landmark_name(l.name).starts_with("ORBITALE"); });
  const Similarity T = random_pose(7);
  const LandmarkFrame f = landmark_head_frame(moved(s, T), nullptr);
  EXPECT_EQ(f.definition, "head_length");
  // The glabella-opisthocranion line rises 7 mm over 157 mm: the frame is
  // that line's, tilted about x against the Frankfurt plane.
  const double tilt = std::atan2(35.0 - 28.0, 75.0 + 82.0);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT(angle_deg(f.to_lps.R * T.R, expected), 1e-7);
}

TEST(LandmarkFrame, RefusesIncompleteRepeatedAndMirroredSets) {
  LandmarkSet s = lps_landmarks();
  s.points.resize(1);
  try {
    (void)landmark_head_frame(s, nullptr);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("porion, tragion or euryon"), std::string::npos) << e.what();
  }
  LandmarkSet twice = lps_landmarks();
  twice.points.push_back({"nasion", {0, -80, 19}});
  EXPECT_THROW((void)landmark_head_frame(twice, nullptr), InputError);
  // Left and right labels on a mirror image: the nasion falls below.
  LandmarkSet mirrored = lps_landmarks();
  for (auto& l : mirrored.points) l.position.z() = -l.position.z();
  EXPECT_THROW((void)landmark_head_frame(mirrored, nullptr), InputError);
}

TEST(LandmarkFrame, RefusesLandmarksFarFromTheSurface) {
  const Mesh sphere = icosphere(70.0, 10).mesh;
  const LandmarkSet s = lps_landmarks();
  EXPECT_NO_THROW((void)landmark_head_frame(s, &sphere));
  const LandmarkSet far = moved(s, Similarity{1.0, Eigen::Matrix3d::Identity(), {0, 0, 150}});
  EXPECT_THROW((void)landmark_head_frame(far, &sphere), InputError);
}

TEST(LandmarkReaders, EveryFormatReadsTheSameSet) {
  ScratchDir dir;
  const LandmarkSet s = lps_landmarks();
  nlohmann::json cps = nlohmann::json::array();
  std::string fcsv =
      "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
      "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
  std::string csv = "name,x,y,z\n";
  int id = 0;
  for (const auto& l : s.points) {
    const auto& p = l.position;
    cps.push_back({{"id", std::to_string(++id)}, {"label", l.name}, {"position", {p.x(), p.y(), p.z()}}});
    char line[256];
    std::snprintf(line, sizeof line, "vtkMRMLMarkupsFiducialNode_%d,%.17g,%.17g,%.17g,0,0,0,1,1,1,0,%s,,\n", id, p.x(),
                  p.y(), p.z(), l.name.c_str());
    fcsv += line;
    std::snprintf(line, sizeof line, "%s,%.17g,%.17g,%.17g\n", l.name.c_str(), p.x(), p.y(), p.z());
    csv += line;
  }
  const nlohmann::json mrk = {
      {"@schema",
       "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
       "markups-schema-v1.0.3.json#"},
      {"markups", {{{"type", "Fiducial"}, {"coordinateSystem", "LPS"}, {"controlPoints", cps}}}}};
  write_file(dir / "l.mrk.json", mrk.dump(2));
  write_file(dir / "l.fcsv", fcsv);
  write_file(dir / "l.csv", csv);
  for (const char* f : {"l.mrk.json", "l.fcsv", "l.csv"}) {
    const LandmarkSet r = read_landmarks(dir / f);
    ASSERT_EQ(r.points.size(), s.points.size()) << f;
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      EXPECT_EQ(r.points[i].name, s.points[i].name) << f;
      EXPECT_EQ(r.points[i].position, s.points[i].position) << f;
    }
    EXPECT_EQ(r.coordinate_system, std::string(f) == "l.csv" ? "" : "LPS") << f;
  }
  write_file(dir / "bad.csv", "nasion,1,2\n");
  EXPECT_THROW((void)read_landmarks(dir / "bad.csv"), InputError);
  write_file(dir / "nan.csv", "nasion,1,2,nan\n");
  EXPECT_THROW((void)read_landmarks(dir / "nan.csv"), InputError);
  write_file(dir / "bad.mrk.json", "{\"markups\": [{\"controlPoints\": [{\"position\": [1, 2]}]}]}");
  EXPECT_THROW((void)read_landmarks(dir / "bad.mrk.json"), InputError);
}

// The bundled infant template (RAS: +x right, +y anterior) with its own
// landmark files: both give a frame close to RAS -> LPS, and both sit on
// the template's surface where the template has one.
TEST(LandmarkFrame, FromTheBundledTemplatesLandmarkFiles) {
  if (!has_shared_data()) GTEST_SKIP() << "SKIPPED: ../shared/data missing";
  const auto dir = shared_data() / "infant-template";
  const Mesh t = read_mesh(dir / "CutExternalHeadSurface.vtp");
  Eigen::Matrix3d ras = Eigen::Matrix3d::Identity();
  ras(0, 0) = ras(1, 1) = -1.0;
  const LandmarkSet photo = read_landmarks(dir / "landmarks_3dphoto_registration.vtp");
  const LandmarkSet ct = read_landmarks(dir / "landmarks_ct_registration.vtp");
  EXPECT_EQ(photo.points.size(), 27u);
  EXPECT_EQ(ct.points.size(), 4u);
  const LandmarkFrame fp = landmark_head_frame(photo, &t);
  EXPECT_EQ(fp.definition, "head_length");  // tragion, glabella, opisthocranion: no orbitale
  std::printf(
      "template 3dphoto landmark frame: %.2f deg from RAS, used %zu landmarks, median %.1f mm from the "
      "surface (its tragia lie below the cut)\n",
      angle_deg(fp.to_lps.R, ras), fp.used.size(), fp.surface_median_mm);
  EXPECT_NEAR(angle_deg(fp.to_lps.R, ras), 5.4, 0.1);  // docs/comparison.md: 5.4 deg
  // The CT set's "EuryonR" and "EuryonL" lie 8.6 mm apart near the middle
  // of the head, 50 mm inside the surface: no left-right axis, refused.
  try {
    (void)landmark_head_frame(ct, &t);
    FAIL() << "the CT landmark set gave a frame";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mm apart"), std::string::npos) << e.what();
  }
  // Equivariant: the rotated template with its rotated landmarks gives the
  // same frame composed with the rotation.
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    const Similarity T = random_pose(seed);
    const Mesh moved_t = transformed(t, T);
    const LandmarkFrame f = landmark_head_frame(moved(photo, T), &moved_t);
    EXPECT_LT(angle_deg(f.to_lps.R * T.R, fp.to_lps.R), 1e-7) << seed;
  }
}

TEST(LandmarkFrame, CompareAndFeaturesTakeLandmarksAndRecordTheRotation) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 6000;
  const Mesh head = infant_head(o).clean;  // LPS
  const Similarity T = random_pose(3);
  write_mesh(transformed(head, T), dir / "posed.ply");
  // Landmarks of the generated head: ear points on its sides at the centre
  // height, orbitale in front, all moved with the head.
  const Eigen::Vector3d lo = head.V.colwise().minCoeff(), hi = head.V.colwise().maxCoeff();
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  LandmarkSet s;
  s.points = {{"tragion_l", {hi.x(), c.y(), c.z()}},
              {"tragion_r", {lo.x(), c.y(), c.z()}},
              {"orbitale_l", {c.x() + 15, lo.y(), c.z()}},
              {"orbitale_r", {c.x() - 15, lo.y(), c.z()}}};
  std::string csv = "name,x,y,z\n";
  for (const auto& l : moved(s, T).points) {
    char line[200];
    std::snprintf(line, sizeof line, "%s,%.17g,%.17g,%.17g\n", l.name.c_str(), l.position.x(), l.position.y(),
                  l.position.z());
    csv += line;
  }
  write_file(dir / "lm.csv", csv);
  const std::string frame = "--input-frame landmarks:" + (dir / "lm.csv").string();
  const RunResult r = run_cranio("--json " + (dir / "s.json").string() + " features " + frame + " " +
                                 (dir / "posed.ply").string() + " -o " + (dir / "f.vtp").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("landmarks, Frankfurt horizontal"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read_file(dir / "s.json"));
  EXPECT_EQ(j["frame"]["method"], "landmarks");
  Eigen::Matrix3d R;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) R(a, b) = j["frame"]["to_lps"]["rotation"][a][b].get<double>();
  EXPECT_LT(angle_deg(R * T.R, Eigen::Matrix3d::Identity()), 1e-6);
  // The written surface is the head in LPS again, up to the frame's origin.
  const Mesh f = read_mesh(dir / "f.vtp");
  const Eigen::Vector3d shift = (f.V.row(0) - head.V.row(0)).transpose();
  EXPECT_LT((f.V.rowwise() - shift.transpose() - head.V).rowwise().norm().maxCoeff(), 1e-6);

  // compare: frame.a.to_lps.rotation is recorded for every kind of frame.
  write_mesh(head, dir / "head.ply");
  const RunResult c2 = run_cranio("compare --input-frame RAS " + (dir / "head.ply").string() + " " +
                                  (dir / "head.ply").string() + " -o " + (dir / "cmp").string());
  ASSERT_EQ(c2.exit_code, 0) << c2.err;
  const auto m = nlohmann::json::parse(read_file(dir / "cmp" / "metrics.json"));
  EXPECT_EQ(m["frame"]["a"]["method"], "code");
  EXPECT_EQ(m["frame"]["a"]["to_lps"]["rotation"][0][0], -1.0);
  EXPECT_EQ(m["frame"]["b"]["to_lps"]["rotation"][2][2], 1.0);
  EXPECT_NE(c2.out.find("frame a: declared RAS"), std::string::npos) << c2.out;
}

TEST(LandmarkFrame, AtlasAddTakesTheInputFrameOfASurface) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 6000;
  const Mesh head = infant_head(o).clean;  // LPS
  Mesh ras = head;
  ras.V.col(0) *= -1.0;
  ras.V.col(1) *= -1.0;
  write_mesh(ras, dir / "ras.ply");
  const std::string store = (dir / "store").string();
  ASSERT_EQ(run_cranio("atlas init '" + store + "'").exit_code, 0);
  const RunResult r = run_cranio("--json '" + (dir / "s.json").string() + "' atlas add '" + store + "' '" +
                                 (dir / "ras.ply").string() + "' --age-months 4 --sex F --input-frame RAS");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "s.json"))["frame"]["code"], "RAS");
  ASSERT_EQ(run_cranio("atlas export '" + store + "' --bin F_3-6m -o '" + (dir / "mean.vtp").string() + "'").exit_code,
            0);
  // A CT is placed by its own headers: another frame is refused, before
  // anything is read.
  std::filesystem::create_directories(dir / "ct");
  const RunResult ct =
      run_cranio("atlas add '" + store + "' '" + (dir / "ct").string() + "' --age-months 4 --sex F --input-frame RAS");
  EXPECT_EQ(ct.exit_code, 3);
  EXPECT_NE(ct.err.find("a CT is placed in LPS by its own headers"), std::string::npos) << ct.err;
  // The bin's template is the head in LPS again: same bounding box.
  const Mesh mean = read_mesh(dir / "mean.vtp");
  EXPECT_LT((mean.V.colwise().minCoeff() - head.V.colwise().minCoeff()).norm(), 1.0);
  EXPECT_LT((mean.V.colwise().maxCoeff() - head.V.colwise().maxCoeff()).norm(), 1.0);
}

TEST(AutoFrame, LowConfidenceStopsCompareUnlessAccepted) {
  ScratchDir dir;
  // A flat slab is no head: the automatic frame cannot be trusted on it.
  Mesh slab = ellipsoid({90.0, 20.0, 8.0}, 14).mesh;
  write_mesh(slab, dir / "slab.ply");
  const std::string args = "compare --input-frame auto " + (dir / "slab.ply").string() + " " +
                           (dir / "slab.ply").string() + " -o " + (dir / "out").string();
  const RunResult r = run_cranio(args);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("low confidence"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--accept-low-confidence"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "metrics.json"));
  const RunResult ok = run_cranio(args + " --accept-low-confidence");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("frame a: auto, confidence low"), std::string::npos) << ok.out;
  const auto m = nlohmann::json::parse(read_file(dir / "out" / "metrics.json"));
  EXPECT_EQ(m["frame"]["a"]["confidence"], "low");
  EXPECT_TRUE(m["frame"]["a"]["to_lps"]["rotation"].is_array());
  EXPECT_NE(read_file(dir / "out" / "report.html").find("confidence low"), std::string::npos);
}

}  // namespace
}  // namespace cranio::test
