// Validation on a real head (label "validation"): `cranio register` of the
// real MRI skin onto a subdivided, posed and noisy copy of itself. The
// moving vertices are vertices of the copy before its pose, so each has a
// true position (docs/registration.md, "Rigid cranio register").
#include <gtest/gtest.h>

#include <cranio/io/mesh_io.h>

#include <nlohmann/json.hpp>
#include <random>

#include "../registration_cases.h"
#include "../test_support.h"
#include "real_scans.h"

namespace cranio::test {
namespace {

struct Landing {
  double rms_true_mm = 0.0;
  bool refined = false;
};

Landing register_onto_posed_copy(const std::string& preset) {
  const Mesh& skin = mri_skin();
  Mesh fixed = subdivide_midpoint(skin);
  const Similarity pose = random_pose(41, 60.0, 20.0, skin.V.colwise().mean().transpose());
  fixed.V = pose.apply(fixed.V);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);  // mm, per coordinate
  for (Eigen::Index i = 0; i < fixed.V.size(); ++i) fixed.V.data()[i] += noise(rng);
  ScratchDir dir;
  write_mesh(skin, dir / "moving.ply");
  write_mesh(fixed, dir / "fixed.ply");
  const RunResult r = run_cranio("--preset " + preset + " --json '" + (dir / "summary.json").string() + "' register '" +
                                 (dir / "moving.ply").string() + "' '" + (dir / "fixed.ply").string() + "' -o '" +
                                 (dir / "moved.ply").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Landing out;
  if (r.exit_code != 0) return out;
  const MatrixX3d truth = pose.apply(skin.V);
  const Mesh moved = read_mesh(dir / "moved.ply");  // read back what the command wrote
  out.rms_true_mm = std::sqrt((moved.V - truth).rowwise().squaredNorm().mean());
  out.refined = nlohmann::json::parse(read_file(dir / "summary.json")).at("refined").get<bool>();
  return out;
}

// The default (CPD on 10k subsets, then point to plane onto the fixed
// surface) lands every vertex within 0.05 mm RMS of its true position.
TEST(RealHeadRegister, TheMriSkinLandsOnItsTruePositionsInAPosedNoisyCopy) {
  REQUIRE_SHARED_DATA();
  const Landing d = register_onto_posed_copy("default");
  EXPECT_TRUE(d.refined);
  EXPECT_LT(d.rms_true_mm, 0.05);
  // The thesis preset registers by CPD alone, on every point; on this pair
  // (100k onto 400k) it lands as close.
  const Landing t = register_onto_posed_copy("thesis");
  EXPECT_FALSE(t.refined);
  EXPECT_LT(t.rms_true_mm, 0.05);
  std::printf("RMS to the true positions: default %.4f mm, thesis %.4f mm\n", d.rms_true_mm, t.rms_true_mm);
}

}  // namespace
}  // namespace cranio::test
