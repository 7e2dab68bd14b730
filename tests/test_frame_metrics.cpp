// metrics.json reads back what the automatic frame found: the anatomical
// evidence of `compare --input-frame auto` is the library's estimate of the
// same file, key by key (docs/comparison.md, "Anatomical check").
#include <gtest/gtest.h>

#include <cranio/compare.h>
#include <cranio/io/mesh_io.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <numbers>

#include "registration_cases.h"
#include "test_support.h"

namespace cranio::test {

TEST(FrameMetrics, TheAnatomyInMetricsIsTheEstimateOfTheSameFile) {
  ScratchDir dir;
  const Mesh head = infant_head(face_head(4)).mesh;
  Similarity T;
  T.R = Eigen::AngleAxisd(100.0 * std::numbers::pi / 180.0, Eigen::Vector3d(0.3, 1.0, 0.4).normalized())
            .toRotationMatrix();
  T.t = Eigen::Vector3d(20.0, -30.0, 15.0);
  write_mesh(transformed(head, T), dir / "a.ply");
  write_mesh(head, dir / "b.ply");
  const RunResult r = run_cranio("compare '" + (dir / "a.ply").string() + "' '" + (dir / "b.ply").string() + "' -o '" +
                                 (dir / "out").string() + "' --input-frame auto");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out" / "metrics.json"));
  const nlohmann::json& j = m["frame"]["a"]["auto"]["anatomy"];
  ASSERT_TRUE(j.is_object()) << m["frame"].dump();

  // The library on the file as written, with the default references.
  const std::vector<Mesh> refs = default_frame_references(HeadOptions{}, FaceCutOptions{});
  std::vector<const Mesh*> ptrs;
  for (const Mesh& ref : refs) ptrs.push_back(&ref);
  const FrameEstimate e = estimate_head_frame(read_mesh(dir / "a.ply"), ptrs);
  const AnatomyEvidence& a = e.anatomy;
  ASSERT_TRUE(a.checked);
  EXPECT_EQ(m["frame"]["a"]["confidence"].get<std::string>(), e.confidence);
  EXPECT_NEAR(j["symmetry_rms_mm"].get<double>(), a.symmetry_rms_mm, 1e-9);
  EXPECT_NEAR(j["symmetry_contrast"].get<double>(), a.symmetry_contrast, 1e-9);
  EXPECT_EQ(j["plane_decisive"].get<bool>(), a.plane_decisive);
  EXPECT_NEAR(j["lateral_deg"].get<double>(), a.lateral_deg, 1e-9);
  EXPECT_EQ(j["nose_found"].get<bool>(), a.nose_found);
  EXPECT_NEAR(j["nose_prominence"].get<double>(), a.nose_prominence, 1e-9);
  EXPECT_NEAR(j["nose_isolation"].get<double>(), a.nose_isolation, 1e-9);
  EXPECT_NEAR(j["dorsum_contrast"].get<double>(), a.dorsum_contrast, 1e-9);
  EXPECT_EQ(j["dorsum_decisive"].get<bool>(), a.dorsum_decisive);
  EXPECT_NEAR(j["nose_anterior_deg"].get<double>(), a.nose_anterior_deg, 1e-9);
  EXPECT_EQ(j["agrees"].get<bool>(), a.agrees);
  EXPECT_EQ(j["overruled_fit"].get<bool>(), a.overruled_fit);
  // And what it says is true of this head: its symmetry plane is the
  // generator's, and the frame agrees with it.
  EXPECT_TRUE(a.plane_decisive);
  EXPECT_TRUE(a.agrees);
  EXPECT_LT(a.lateral_deg, 5.0);
}

}  // namespace cranio::test
