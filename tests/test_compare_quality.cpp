// The comparison's registration quality gate ([compare.quality];
// docs/comparison.md, "Registration quality"): a real difference passes, a
// registration that did not land is refused before anything is written,
// and --accept-poor-registration goes on with the report saying so.
#include <gtest/gtest.h>

#include <cranio/compare.h>
#include <cranio/io/mesh_io.h>
#include <cranio/synth.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <numbers>

#include "registration_cases.h"
#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

HeadOptions head_options() {
  HeadOptions o;
  o.vertices = 6000;
  o.noise_mm = 0.1;
  return o;
}

}  // namespace

// A head against itself flattened by 6 mm at the right back, and slightly
// turned: a real difference, which the gate must let through.
TEST(CompareQuality, ARealDifferencePasses) {
  const Mesh a = infant_head(head_options()).mesh;
  HeadOptions flat = head_options();
  flat.flatten_region = "right_posterior";
  flat.flatten_depth_mm = 6.0;
  const Mesh b = turned(infant_head(flat).mesh, 8.0, Eigen::Vector3d(0.2, 0.3, 1.0));
  const Comparison c = compare_surfaces(a, b);
  std::printf("flattened: overlap %.3f, median %.3f mm, turned %.2f deg, scale %.4f, rms %.3f mm\n", c.quality.overlap,
              c.quality.median_mm, c.quality.rotation_deg, c.quality.scale, c.quality.rms_mm);
  EXPECT_TRUE(c.quality.passed) << c.quality.failures;
  EXPECT_GT(c.quality.overlap, 0.95);
  EXPECT_LT(c.quality.median_mm, 0.5);
  EXPECT_NEAR(c.quality.rotation_deg, 8.0, 1.0);
  EXPECT_GT(c.quality.covered, b.V.rows() / 2);
}

// The figures read what the registration did: b given turned by 120
// degrees about the vertical comes out either turned back (more than the
// frames allow) or stuck off a; either way the gate fails it.
TEST(CompareQuality, ARegistrationThatDidNotLandFails) {
  const Mesh a = infant_head(head_options()).mesh;
  HeadOptions o = head_options();
  o.face = true;
  const Mesh b = turned(infant_head(o).mesh, 120.0, Eigen::Vector3d(0.0, 0.0, 1.0));
  const Comparison c = compare_surfaces(a, b);
  std::printf("turned 120: overlap %.3f, median %.3f mm, turned %.2f deg: %s\n", c.quality.overlap, c.quality.median_mm,
              c.quality.rotation_deg, c.quality.failures.c_str());
  EXPECT_FALSE(c.quality.passed);
  EXPECT_FALSE(c.quality.failures.empty());
  // Each failure it names is true of the figures.
  if (c.quality.failures.find("turned by") != std::string::npos) {
    EXPECT_GT(c.quality.rotation_deg, 45.0);
  }
  if (c.quality.failures.find("% of b within") != std::string::npos) {
    EXPECT_LT(c.quality.overlap, 0.5);
  }
}

// Through the CLI: exit 3 with the figures on one line and no output
// folder; with --accept-poor-registration the comparison is written, and
// metrics.json and the report's top say it failed.
TEST(CompareQuality, CompareRefusesUnlessAcceptedAndThenSaysSo) {
  ScratchDir dir;
  HeadOptions o = head_options();
  write_mesh(infant_head(o).mesh, dir / "a.ply");
  o.face = true;
  write_mesh(turned(infant_head(o).mesh, 120.0, Eigen::Vector3d(0.0, 0.0, 1.0)), dir / "b.ply");
  const std::string args = "compare '" + (dir / "a.ply").string() + "' '" + (dir / "b.ply").string() + "' -o '";
  const RunResult refused = run_cranio(args + (dir / "out").string() + "'");
  EXPECT_EQ(refused.exit_code, 3) << refused.err;
  EXPECT_NE(refused.err.find("b did not land on a"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--accept-poor-registration"), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a refused comparison wrote its folder";

  const RunResult accepted = run_cranio(args + (dir / "out").string() + "' --accept-poor-registration");
  ASSERT_EQ(accepted.exit_code, 0) << accepted.err;
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out" / "metrics.json"));
  const nlohmann::json& q = m["registration"]["quality"];
  EXPECT_FALSE(q["passed"].get<bool>());
  EXPECT_TRUE(q["accepted"].get<bool>());
  EXPECT_FALSE(q["failures"].get<std::string>().empty());
  const std::string html = read_file(dir / "out" / "report.html");
  EXPECT_NE(html.find("registration quality: b did not land on a"), std::string::npos);
  EXPECT_NE(html.find("FAILED: "), std::string::npos);
  const std::string config = read_file(dir / "out" / "config.toml");
  EXPECT_NE(config.find("[compare.quality]"), std::string::npos);
}

}  // namespace cranio::test
