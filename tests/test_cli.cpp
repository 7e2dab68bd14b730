// The cranio binary: exit codes, one-line messages, JSON keys, atomic output.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/synth.h>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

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
  const RunResult r = run_cranio("mesh info --units mm cube.ply --json info.json", dir.path());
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
  const RunResult r = run_cranio("mesh convert --units mm in.vtp out.ply", dir.path());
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
  // The CT patient is a normal head with a 5 mm right-posterior flattening:
  // its deviation from the demo atlas is deepest there (head frame: x left,
  // y superior, z anterior), close to the depth put on it.
  const auto& atlas = j["atlas"];
  const double deepest = atlas["patient_min_signed_distance_mm"].get<double>();
  EXPECT_LT(deepest, -3.5);
  EXPECT_GT(deepest, -6.0);
  const auto& at = atlas["patient_most_inside_head_frame_mm"];
  ASSERT_EQ(at.size(), 3u);
  EXPECT_LT(at[0].get<double>(), -15.0) << at.dump();  // right
  EXPECT_LT(at[2].get<double>(), -25.0) << at.dump();  // posterior
  EXPECT_LT(atlas["patient_min_z"].get<double>(), -2.0);
}

TEST(Cli, ThesisPresetRuns) {
  ScratchDir dir;
  write_mesh(unit_cube(), dir / "cube.ply");
  EXPECT_EQ(run_cranio("--preset thesis mesh info --units mm cube.ply", dir.path()).exit_code, 0);
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

// A generated head and a copy in `pose`, written into `dir` as the
// registration's moving and fixed meshes.
HeadResult write_posed_pair(const ScratchDir& dir, int vertices, const Similarity& pose,
                            const std::string& moving = "moving.ply", const std::string& fixed = "fixed.ply") {
  HeadOptions o;
  o.vertices = vertices;
  HeadResult h = infant_head(o);
  write_mesh(h.mesh, dir / moving);
  write_mesh(transformed(h.mesh, pose), dir / fixed);
  return h;
}

TEST(CliRegister, JsonKeysAndCorrespondenceCsv) {
  ScratchDir dir;
  const Similarity T = random_similarity({25.0, 15.0, 0.9, 1.1}, 3);
  const HeadResult h = write_posed_pair(dir, 2000, T);
  const RunResult r =
      run_cranio("register moving.ply fixed.ply -o moved.ply --correspondence corr.csv --json reg.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(dir / "reg.json"));
  for (const char* key :
       {"transform", "rotation", "translation", "scale", "sigma2", "iterations", "converged", "seconds", "rms"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["transform"].size(), 4u);
  EXPECT_NEAR(j["scale"].get<double>(), T.scale, 1e-6);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["transform"][i][k].get<double>(), T.scale * T.R(i, k), 1e-6);
  const Mesh moved = read_mesh(dir / "moved.ply");
  EXPECT_LT((moved.V - transformed(h.mesh, T).V).cwiseAbs().maxCoeff(), 1e-4);
  const std::string csv = read_file(dir / "corr.csv");
  EXPECT_EQ(csv.rfind("fixed_index,moving_index,distance_mm\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), h.mesh.V.rows() + 1);
  EXPECT_TRUE(fs::exists(dir / "moved.ply.config.toml"));
}

TEST(CliRegister, StartsFlagAndLevelReport) {
  ScratchDir dir;
  const HeadResult h = write_posed_pair(dir, 1500, random_similarity({25.0, 15.0, 0.9, 1.1}, 4));
  const RunResult r = run_cranio("register moving.ply fixed.ply -o moved.ply --starts 3 --json reg.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_file(dir / "reg.json"));
  ASSERT_FALSE(j["levels"].empty());
  EXPECT_NE(j["levels"][0]["stop_reason"].get<std::string>().find("of 3"), std::string::npos);
  EXPECT_EQ(j["levels"].back()["fixed_points"].get<long>(), h.mesh.V.rows());
  EXPECT_EQ(run_cranio("register moving.ply fixed.ply -o moved.ply --starts 9", dir.path()).exit_code, 2);
}

TEST(CliRegister, BadInputExitsThree) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 2000;
  write_mesh(infant_head(o).mesh, dir / "good.ply");
  write_file(dir / "empty.obj", "");
  write_file(dir / "three.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  write_file(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nv 1 1 1\n");
  write_file(dir / "same.obj", "v 1 1 1\nv 1 1 1\nv 1 1 1\nv 1 1 1\nv 1 1 1\n");
  for (const char* bad : {"empty.obj", "three.obj", "nan.obj", "same.obj"}) {
    const RunResult r = run_cranio(std::string("register ") + bad + " good.ply -o out.ply", dir.path());
    EXPECT_EQ(r.exit_code, 3) << bad << ": " << r.err;
    EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.ply"));
  }
}

TEST(CliRegister, NonConvergenceIsReportedNotFatal) {
  ScratchDir dir;
  write_posed_pair(dir, 2000, random_similarity({30.0, 10.0, 1.0, 1.0}, 2), "a.ply", "b.ply");
  write_file(dir / "few.toml", "[registration]\nmax_iterations = 2\n");
  const RunResult r = run_cranio("--config few.toml register a.ply b.ply -o m.ply --json r.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(read_file(dir / "r.json"))["converged"].get<bool>());
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {

TEST(CliFeatures, WritesArraysCsvAndColours) {
  ScratchDir dir;
  write_mesh(icosphere(60.0, 16).mesh, dir / "s.ply");
  const RunResult r = run_cranio("features s.ply -o f.vtp --csv f.csv --json f.json", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh m = read_mesh(dir / "f.vtp");
  for (const char* a : {"Normals", "area", "k1", "k2", "H", "K"}) EXPECT_TRUE(m.arrays.count(a)) << a;
  EXPECT_NEAR(m.arrays.at("H").mean(), 1.0 / 60.0, 5e-4);  // accuracy itself: test_features.cpp
  EXPECT_TRUE(m.has_colors());
  const std::string csv = read_file(dir / "f.csv");
  EXPECT_EQ(csv.rfind("x,y,z,nx,ny,nz,area,k1,k2,H,K\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), m.V.rows() + 1);
  EXPECT_EQ(run_cranio("features missing.ply -o f2.vtp", dir.path()).exit_code, 3);
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

nlohmann::json compare_metrics(const ScratchDir& dir, const std::string& a, const std::string& b,
                               const std::string& out) {
  const RunResult r = run_cranio("compare " + a + " " + b + " -o " + out, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(read_file(dir / out / "metrics.json"));
}

TEST(CliCompare, IdenticalHeadsGiveZeroChangeAndFixedKeys) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 6000;
  write_mesh(infant_head(o).mesh, dir / "a.ply");
  const auto m = compare_metrics(dir, "a.ply", "a.ply", "out");
  for (const char* side : {"a", "b"}) {
    for (const char* k : {"LAFS", "RAFS", "AS", "LPFS", "RPFS"}) EXPECT_TRUE(m[side].contains(k)) << k;
    for (const char* k : {"cephalic_index", "cvai", "head_circumference_mm", "volume_ml"})
      EXPECT_TRUE(m[side]["indices"].contains(k)) << k;
  }
  for (const char* t : {"0.25", "0.5", "0.75"})
    for (const char* k : {"max", "min", "mean", "gaussian"}) EXPECT_EQ(m["DS"][t][k].get<double>(), 0.0) << t << k;
  EXPECT_TRUE(m.contains("registration"));
  EXPECT_TRUE(m.contains("parameters"));
  EXPECT_NEAR(m["a"]["indices"]["cephalic_index"].get<double>(), 100.0 * o.width_mm / o.length_mm, 0.5);
  for (const char* f : {"a_features.vtp", "metrics.json", "report.html", "config.toml"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  // The per-map files only on request (--outputs all, [compare.outputs]).
  for (const char* f : {"b_features.vtp", "a_H.ply", "dc_H.ply", "per_vertex.csv"})
    EXPECT_FALSE(fs::exists(dir / "out" / f)) << f;
  const Mesh va = read_mesh(dir / "out" / "a_features.vtp");
  EXPECT_LT(va.arrays.at("DC_H").cwiseAbs().maxCoeff(), 1e-9);  // rounding of the 1e-14 mm registration residual
}

TEST(CliCompare, FlatteningShowsAndSurvivesASimilarityMove) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 6000;
  write_mesh(infant_head(o).mesh, dir / "a.ply");
  o.flatten_region = "left_anterior";
  o.flatten_depth_mm = 6.0;
  const Mesh flat = infant_head(o).mesh;
  write_mesh(flat, dir / "b.ply");
  write_mesh(transformed(flat, random_similarity({25.0, 20.0, 0.9, 1.1}, 4)), dir / "b_moved.ply");
  const auto m = compare_metrics(dir, "a.ply", "b.ply", "out");
  // The left is flatter: the default's sector volumes (the left forehead
  // sector, which reaches over the whole quadrant, holds about 3 % less
  // volume) and the thesis's 3.14 beside them.
  EXPECT_EQ(m["b"]["flatness_measure"], "sector_volume");
  EXPECT_LT(m["b"]["AS"].get<double>(), -0.025);
  EXPECT_LT(m["b"]["thesis_3_14"]["AS"].get<double>(), -0.05);
  EXPECT_LT(std::abs(m["a"]["AS"].get<double>()), 0.03);  // 6k-vertex sampling; 0.01 at 20k in test_compare
  EXPECT_GT(m["DS"]["0.25"]["mean"].get<double>(), 0.0);
  const auto moved = compare_metrics(dir, "a.ply", "b_moved.ply", "out2");
  for (const char* k : {"AS", "LAFS", "RAFS"}) {
    EXPECT_NEAR(moved["b"][k].get<double>(), m["b"][k].get<double>(), 1e-3 * std::abs(m["b"][k].get<double>())) << k;
    const double thesis = m["b"]["thesis_3_14"][k].get<double>();
    EXPECT_NEAR(moved["b"]["thesis_3_14"][k].get<double>(), thesis, 1e-3 * std::abs(thesis)) << k;
  }
  EXPECT_NEAR(moved["DS"]["0.25"]["mean"].get<double>(), m["DS"]["0.25"]["mean"].get<double>(),
              1e-3 * m["DS"]["0.25"]["mean"].get<double>());
}

TEST(CliCompare, BadInputExitsThree) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 3000;
  const Mesh head = infant_head(o).mesh;
  write_mesh(head, dir / "a.ply");
  Similarity to_metres;
  to_metres.scale = 0.001;
  write_mesh(transformed(head, to_metres), dir / "metres.ply");
  write_file(dir / "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n");
  write_file(dir / "empty.ply", "");
  // A non-manifold copy: one extra face on an existing edge.
  Mesh nm = head;
  nm.F.conservativeResize(nm.F.rows() + 1, 3);
  nm.F.row(nm.F.rows() - 1) << head.F(0, 0), head.F(0, 1), head.F(100, 2);
  write_mesh(nm, dir / "nonmanifold.ply");
  // A head in metres declared as mm is not a head in mm (by default it is
  // recognised and scaled: test_real_files.cpp, Units).
  for (const char* bad : {"metres.ply --units mm", "nan.obj", "empty.ply", "nonmanifold.ply"}) {
    const RunResult r = run_cranio(std::string("compare a.ply ") + bad + " -o out", dir.path());
    EXPECT_EQ(r.exit_code, 3) << bad << ": " << r.err;
    const std::string file = std::string(bad).substr(0, std::string(bad).find(' '));
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
  }
}

}  // namespace
}  // namespace cranio::test
