// The cranio binary: exit codes, one-line messages, JSON keys, atomic output.
#include <gtest/gtest.h>

#include <cranio/fixtures.h>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(Cli, VersionAndHelp) {
  const RunResult v = run_cranio("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find(version()), std::string::npos);
  const RunResult h = run_cranio("mesh info --help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("mesh"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_cranio("").exit_code, 2);
  EXPECT_EQ(run_cranio("mesh").exit_code, 2);
  EXPECT_EQ(run_cranio("mesh info").exit_code, 2);
  EXPECT_EQ(run_cranio("frobnicate").exit_code, 2);
  EXPECT_EQ(run_cranio("mesh info a.ply --no-such-flag").exit_code, 2);
}

TEST(Cli, MeshInfoJsonOnRealTemplate) {
  if (!has_shared_data()) GTEST_SKIP() << "shared data not present";
  ScratchDir dir;
  const fs::path vtp = shared_data() / "infant-template" / "CutExternalHeadSurface.vtp";
  const RunResult r = run_cranio("mesh info '" + vtp.string() + "' --json '" + (dir / "out.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(dir / "out.json"));
  EXPECT_EQ(j["vertices"], 14969);
  EXPECT_EQ(j["faces"], 29550);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["boundary_edges"], 380);
  EXPECT_EQ(j["non_manifold_edges"], 0);
  EXPECT_EQ(j["degenerate_faces"], 0);
  EXPECT_TRUE(j["volume_mm3"].is_null());
  EXPECT_GT(j["area_mm2"].get<double>(), 0);
  EXPECT_EQ(j["bbox"]["min"].size(), 3u);
  EXPECT_EQ(j["bbox"]["max"].size(), 3u);
}

TEST(Cli, MeshInfoJsonVolumeForClosedMesh) {
  ScratchDir dir;
  write_mesh(unit_cube(), dir / "cube.ply");
  const RunResult r = run_cranio("mesh info cube.ply --json info.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(dir / "info.json"));
  EXPECT_NEAR(j["volume_mm3"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["area_mm2"].get<double>(), 6.0, 1e-12);
}

// Each bad input: exit 3, exactly one line on stderr naming the file.
void expect_bad_input(const ScratchDir& dir, const std::string& name, const std::string& what) {
  const RunResult r = run_cranio("mesh info '" + name + "' --json out.json", dir.path());
  EXPECT_EQ(r.exit_code, 3) << name << ": " << r.err;
  EXPECT_EQ(count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

TEST(Cli, BadInputExitsThreeWithOneLine) {
  ScratchDir dir;
  write_mesh(icosphere(10, 8).mesh, dir / "full.ply");
  const std::string bytes = read_file(dir / "full.ply");
  write_file(dir / "truncated.ply", bytes.substr(0, bytes.size() / 2));
  expect_bad_input(dir, "truncated.ply", "truncated");

  write_file(dir / "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  expect_bad_input(dir, "range.obj", "out of range");

  write_file(dir / "nan.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n");
  expect_bad_input(dir, "nan.obj", "NaN");

  write_file(dir / "empty.stl", "");
  expect_bad_input(dir, "empty.stl", "empty");

  write_file(dir / "mesh.abc", "whatever");
  expect_bad_input(dir, "mesh.abc", "unknown mesh extension");

  fs::create_directories(dir / "folder.ply");
  expect_bad_input(dir, "folder.ply", "folder");

  expect_bad_input(dir, "missing.vtp", "not found");
}

TEST(Cli, ConvertKeepsArraysAndWritesResolvedConfig) {
  ScratchDir dir;
  Mesh m = icosphere(10, 4).mesh;
  m.arrays["H"] = Eigen::VectorXd::Constant(m.V.rows(), 0.1);
  write_mesh(m, dir / "in.vtp");
  const RunResult r = run_cranio("mesh convert in.vtp out.ply", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh back = read_mesh(dir / "out.ply");
  EXPECT_EQ(back.V, m.V);
  EXPECT_EQ(back.arrays.at("H"), m.arrays.at("H"));
  ASSERT_TRUE(fs::exists(dir / "out.ply.config.toml"));
  EXPECT_NE(read_file(dir / "out.ply.config.toml").find("[mesh_info]"), std::string::npos);
}

TEST(Cli, FailedConvertLeavesNoFile) {
  ScratchDir dir;
  write_mesh(icosphere(10, 4).mesh, dir / "in.ply");
  EXPECT_EQ(run_cranio("mesh convert in.ply out.off", dir.path()).exit_code, 3);  // OFF is read-only
  EXPECT_FALSE(fs::exists(dir / "out.off"));
  EXPECT_EQ(run_cranio("mesh convert in.ply no/such/folder/out.ply", dir.path()).exit_code, 3);
  write_file(dir / "bad.ply", "ply\nformat ascii 1.0\n");
  EXPECT_EQ(run_cranio("mesh convert bad.ply out.ply", dir.path()).exit_code, 3);
  EXPECT_FALSE(fs::exists(dir / "out.ply"));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(Cli, BadConfigExitsThree) {
  ScratchDir dir;
  write_file(dir / "c.toml", "[mesh_info]\nrelative_area_epsilon = 1\n");
  write_mesh(unit_cube(), dir / "cube.ply");
  const RunResult r = run_cranio("--config c.toml mesh info cube.ply", dir.path());
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("relative_area_epsilon"), std::string::npos) << r.err;
  EXPECT_EQ(count_lines(r.err), 1);
  EXPECT_EQ(run_cranio("--preset nope mesh info cube.ply", dir.path()).exit_code, 3);
}

TEST(Cli, DemoRunsOnGeneratedHeads) {
  ScratchDir dir;
  write_file(dir / "small.toml", "[demo]\nheads = 4\nvertices = 3000\n");
  const RunResult r = run_cranio("--config small.toml demo -o out --json demo.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(dir / "demo.json"));
  ASSERT_EQ(j["heads"].size(), 4u);
  for (const auto& h : j["heads"]) {
    EXPECT_EQ(h["components"], 1);
    EXPECT_TRUE(fs::exists(h["file"].get<std::string>()) || fs::exists(dir / h["file"].get<std::string>()));
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "config.toml"));
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  EXPECT_NE(r.out.find("left_anterior_flat"), std::string::npos);
}

TEST(Cli, ThesisPresetRuns) {
  ScratchDir dir;
  write_mesh(unit_cube(), dir / "cube.ply");
  EXPECT_EQ(run_cranio("--preset thesis mesh info cube.ply", dir.path()).exit_code, 0);
}

}  // namespace
}  // namespace cranio::test
