// The mesh tools against ground truth: holes closed on
// the sphere they were cut from, exact plane crops, target counts reached,
// Taubin keeping the volume, transforms applied to vertices and normals,
// duplicate vertices merged; and each `cranio mesh` command end to end.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>

#include "test_support.h"

namespace cranio::test {
namespace {

// A sphere of radius 50 mm coloured by height, with the faces whose
// centroids lie within each cap (axis, half-angle in degrees) removed.
Mesh holed_sphere(const std::vector<std::pair<Eigen::Vector3d, double>>& caps, int frequency = 30) {
  Mesh m = icosphere(50.0, frequency).mesh;
  m.colors.resize(m.V.rows(), 3);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const auto c = static_cast<std::uint8_t>(std::lround(127.5 + 2.5 * m.V(i, 2)));
    m.colors.row(i) << c, 0, static_cast<std::uint8_t>(255 - c);
  }
  std::vector<char> keep(static_cast<std::size_t>(m.F.rows()), 1);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))).transpose().normalized();
    for (const auto& [a, deg] : caps)
      if (std::acos(std::clamp(c.dot(a.normalized()), -1.0, 1.0)) < deg * std::numbers::pi / 180.0)
        keep[static_cast<std::size_t>(f)] = 0;
  }
  MatrixX3i F(std::count(keep.begin(), keep.end(), 1), 3);
  Eigen::Index r = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    if (keep[static_cast<std::size_t>(f)]) F.row(r++) = m.F.row(f);
  m.F = F;
  return m;
}

TEST(FillHoles, ClosesCapsOnTheSphereTheyWereCutFrom) {
  const Mesh closed = icosphere(50.0, 30).mesh;
  const Mesh holed = holed_sphere({{Eigen::Vector3d::UnitZ(), 15.0}, {-Eigen::Vector3d::UnitX(), 15.0}});
  ASSERT_EQ(boundary_loops(holed).size(), 2u);
  HoleFillingReport r;
  const Mesh filled = fill_holes(holed, {}, &r);
  const MeshInfo mi = mesh_info(filled);
  EXPECT_EQ(r.holes_found, 2);
  EXPECT_EQ(r.holes_filled, 2);
  EXPECT_EQ(mi.boundary_edges, 0);
  EXPECT_EQ(mi.non_manifold_edges, 0);
  EXPECT_EQ(mi.inconsistent_edges, 0);
  ASSERT_TRUE(mi.volume_mm3.has_value());
  const double v_closed = signed_volume(closed);
  EXPECT_NEAR(*mi.volume_mm3 / v_closed, 1.0, 0.002) << *mi.volume_mm3 << " vs " << v_closed;
  // The faired patch lies on the sphere: the new vertices' radii.
  double worst = 0.0;
  for (Eigen::Index i = holed.V.rows(); i < filled.V.rows(); ++i)
    worst = std::max(worst, std::abs(filled.V.row(i).norm() - 50.0));
  EXPECT_LT(worst, 0.5) << "faired patch off the sphere by " << worst << " mm";
  // The removed area: what the holes' faces had.
  EXPECT_NEAR(r.filled_area_mm2 / (surface_area(closed) - surface_area(holed)), 1.0, 0.03);
  // Colours follow: the new vertices' colours interpolate their rims'.
  ASSERT_TRUE(filled.has_colors());
  for (Eigen::Index i = holed.V.rows(); i < filled.V.rows(); ++i) {
    const double expected = 127.5 + 2.5 * filled.V(i, 2);
    EXPECT_NEAR(filled.colors(i, 0), expected, 12.0) << i;
  }
  // A flat patch is measurably worse than the faired one.
  HoleFillingOptions flat;
  flat.fair = false;
  const Mesh f2 = fill_holes(holed, flat);
  double worst_flat = 0.0;
  for (Eigen::Index i = holed.V.rows(); i < f2.V.rows(); ++i)
    worst_flat = std::max(worst_flat, std::abs(f2.V.row(i).norm() - 50.0));
  EXPECT_GT(worst_flat, 3.0 * worst);
}

TEST(FillHoles, LeavesLongLoopsOpen) {
  // The open base of a scan (a 60 degree cap, about 272 mm round) and a
  // small hole at the top.
  const Mesh m = holed_sphere({{-Eigen::Vector3d::UnitZ(), 60.0}, {Eigen::Vector3d::UnitZ(), 10.0}});
  HoleFillingOptions o;
  o.max_perimeter_mm = 100.0;
  HoleFillingReport r;
  const Mesh filled = fill_holes(m, o, &r);
  EXPECT_EQ(r.holes_found, 2);
  EXPECT_EQ(r.holes_filled, 1);
  ASSERT_EQ(r.open_perimeters_mm.size(), 1u);
  // The loop follows the removed faces' zig-zag edge: longer than the circle.
  const double circle = 2.0 * std::numbers::pi * 50.0 * std::sin(60.0 * std::numbers::pi / 180.0);
  EXPECT_GT(r.open_perimeters_mm[0], circle);
  EXPECT_LT(r.open_perimeters_mm[0], 1.5 * circle);
  const auto loops = boundary_loops(filled);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_LT(filled.V(loops[0].vertices[0], 2), 0.0);  // the base is what stays open
}

TEST(CropByPlane, CutsExactlyAtThePlaneAndInterpolatesColours) {
  Mesh s = holed_sphere({}, 40);
  const Mesh out = crop_by_plane(s, {0, 0, 10}, {0, 0, 1});
  EXPECT_GE(out.V.col(2).minCoeff(), 10.0 - 1e-9);
  const auto loops = boundary_loops(out);
  ASSERT_EQ(loops.size(), 1u);
  const double rim = 2.0 * std::numbers::pi * std::sqrt(50.0 * 50.0 - 100.0);
  EXPECT_NEAR(loops[0].perimeter_mm / rim, 1.0, 0.005);
  for (int v : loops[0].vertices) EXPECT_NEAR(out.V(v, 2), 10.0, 1e-9);
  // Area of the spherical zone above z = 10: 2 pi r h.
  EXPECT_NEAR(surface_area(out) / (2.0 * std::numbers::pi * 50.0 * 40.0), 1.0, 0.01);
  ASSERT_TRUE(out.has_colors());
  for (int v : loops[0].vertices) EXPECT_NEAR(out.colors(v, 0), 127.5 + 25.0, 1.0);
  EXPECT_EQ(mesh_info(out).inconsistent_edges, 0);
  EXPECT_EQ(mesh_info(out).non_manifold_edges, 0);
}

// A ball around the sphere's north pole keeps exactly the faces wholly
// inside it, uncut, with their colours; every face outside is gone.
TEST(CropByPlane, FacesWithinABallAreKeptWhole) {
  const Mesh s = holed_sphere({}, 40);
  const Eigen::Vector3d centre(0, 0, 50);
  const double radius = 40.0;
  const Mesh out = faces_within_ball(s, centre, radius);
  Eigen::Index inside = 0;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    bool all = true;
    for (int k = 0; k < 3; ++k) all = all && (s.V.row(s.F(f, k)).transpose() - centre).norm() <= radius;
    inside += all ? 1 : 0;
  }
  EXPECT_EQ(out.F.rows(), inside);
  EXPECT_GT(inside, 0);
  EXPECT_LT(inside, s.F.rows());
  for (Eigen::Index v = 0; v < out.V.rows(); ++v) EXPECT_LE((out.V.row(v).transpose() - centre).norm(), radius);
  EXPECT_EQ(mesh_info(out).isolated_vertices, 0);
  ASSERT_TRUE(out.has_colors());
  EXPECT_EQ(out.colors.rows(), out.V.rows());
  EXPECT_THROW(faces_within_ball(s, centre, -1.0), InputError);
}

TEST(Decimation, ReachesAFaceTarget) {
  const Mesh m = icosphere(50.0, 40).mesh;  // 32,000 faces
  DecimationOptions d;
  d.target_faces = 5000;
  const Mesh out = decimate_mesh(m, d);
  EXPECT_LE(out.F.rows(), 5000);
  EXPECT_GE(out.F.rows(), 4900);
  EXPECT_EQ(mesh_info(out).boundary_edges, 0);
}

TEST(CarryAttributes, CleanupKeepsColoursThroughAVertexMerge) {
  // A triangle soup: every face with its own three vertices, as STL gives.
  const Mesh s = holed_sphere({}, 8);
  Mesh soup;
  soup.V.resize(3 * s.F.rows(), 3);
  soup.F.resize(s.F.rows(), 3);
  soup.colors.resize(3 * s.F.rows(), 3);
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      soup.V.row(3 * f + k) = s.V.row(s.F(f, k));
      soup.colors.row(3 * f + k) = s.colors.row(s.F(f, k));
      soup.F(f, k) = static_cast<int>(3 * f + k);
    }
  const Mesh out = cleanup_mesh(soup);
  EXPECT_EQ(out.V.rows(), s.V.rows());
  EXPECT_EQ(mesh_info(out).boundary_edges, 0);
  ASSERT_TRUE(out.has_colors());
  for (Eigen::Index i = 0; i < out.V.rows(); ++i)
    EXPECT_EQ(out.colors(i, 0), static_cast<std::uint8_t>(std::lround(127.5 + 2.5 * out.V(i, 2))));
}

// --- the commands, end to end ------------------------------------------

nlohmann::json summary(const ScratchDir& dir) {
  return nlohmann::json::parse(read_file(dir / "s.json"));
}

TEST(MeshCommands, FillHolesClosesAndReports) {
  ScratchDir dir;
  write_mesh(holed_sphere({{Eigen::Vector3d::UnitZ(), 12.0}}), dir / "holed.ply");
  const RunResult r = run_cranio("--json " + (dir / "s.json").string() + " mesh fill-holes " +
                                 (dir / "holed.ply").string() + " " + (dir / "filled.ply").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh out = read_mesh(dir / "filled.ply");
  EXPECT_EQ(mesh_info(out).boundary_edges, 0);
  EXPECT_TRUE(out.has_colors());
  const auto j = summary(dir);
  EXPECT_EQ(j["report"]["holes_filled"], 1);
  EXPECT_GT(j["report"]["filled_area_mm2"].get<double>(), 300.0);
  EXPECT_EQ(j["out"]["boundary_edges"], 0);
  EXPECT_NE(r.out.find("holes_filled: 1"), std::string::npos) << r.out;
  // The record holds what ran, with the flag applied.
  const RunResult r2 = run_cranio("mesh fill-holes --max-perimeter-mm 5 " + (dir / "holed.ply").string() + " " +
                                  (dir / "open.ply").string());
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_GT(mesh_info(read_mesh(dir / "open.ply")).boundary_edges, 0);
  EXPECT_NE(read_file(dir / "open.ply.config.toml").find("max_perimeter_mm = 5"), std::string::npos);
}

TEST(MeshCommands, SmoothTaubinKeepsTheVolume) {
  ScratchDir dir;
  AnalyticMesh s = icosphere(50.0, 20);
  // Noise of 0.5 mm along the normals, deterministic.
  for (Eigen::Index i = 0; i < s.mesh.V.rows(); ++i)
    s.mesh.V.row(i) *= 1.0 + 0.01 * std::sin(12.9898 * static_cast<double>(i));
  write_mesh(s.mesh, dir / "noisy.ply");
  for (const std::string method : {"taubin", "laplacian"}) {
    const RunResult r =
        run_cranio("--json " + (dir / "s.json").string() + " mesh smooth --method " + method + " --iterations 30 " +
                   (dir / "noisy.ply").string() + " " + (dir / (method + ".ply")).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double v = *mesh_info(read_mesh(dir / (method + ".ply"))).volume_mm3;
    const double v0 = 4.0 / 3.0 * std::numbers::pi * 50.0 * 50.0 * 50.0;
    if (method == "taubin")
      EXPECT_NEAR(v / v0, 1.0, 0.005) << method;
    else
      EXPECT_LT(v / v0, 0.97) << method;
  }
}

TEST(MeshCommands, DecimateCropTransformClean) {
  ScratchDir dir;
  Mesh s = holed_sphere({}, 40);
  s.arrays["Normals"] = s.V.rowwise().normalized();
  write_mesh(s, dir / "s.vtp");
  const std::string in = (dir / "s.vtp").string();

  ASSERT_EQ(run_cranio("mesh decimate --faces 4000 " + in + " " + (dir / "d.ply").string()).exit_code, 0);
  const Mesh d = read_mesh(dir / "d.ply");
  EXPECT_LE(d.F.rows(), 4000);
  EXPECT_GE(d.F.rows(), 3900);
  EXPECT_TRUE(d.has_colors());
  EXPECT_NE(run_cranio("mesh decimate " + in + " " + (dir / "x.ply").string()).exit_code, 0);

  ASSERT_EQ(run_cranio("mesh crop --plane 0,0,-20,0,0,1 " + in + " " + (dir / "c.vtp").string()).exit_code, 0);
  const Mesh c = read_mesh(dir / "c.vtp");
  EXPECT_GE(c.V.col(2).minCoeff(), -20.0 - 1e-9);
  ASSERT_EQ(run_cranio("mesh crop --keep-below --plane 0,0,-20,0,0,1 " + in + " " + (dir / "b.vtp").string()).exit_code,
            0);
  EXPECT_LE(read_mesh(dir / "b.vtp").V.col(2).maxCoeff(), -20.0 + 1e-9);

  // 90 degrees about z, then 10 mm along x; normals turn too.
  const std::string rot = "\"0 -1 0 10  1 0 0 0  0 0 1 0  0 0 0 1\"";
  ASSERT_EQ(run_cranio("mesh transform --matrix " + rot + " " + in + " " + (dir / "t.vtp").string()).exit_code, 0);
  const Mesh t = read_mesh(dir / "t.vtp");
  ASSERT_EQ(t.V.rows(), s.V.rows());
  for (Eigen::Index i = 0; i < s.V.rows(); i += 97) {
    EXPECT_NEAR(t.V(i, 0), -s.V(i, 1) + 10.0, 1e-9);
    EXPECT_NEAR(t.V(i, 1), s.V(i, 0), 1e-9);
    EXPECT_NEAR(t.arrays.at("Normals")(i, 0), -s.arrays.at("Normals")(i, 1), 1e-9);
  }
  // A mirror keeps the faces outward.
  ASSERT_EQ(
      run_cranio("mesh transform --matrix \"-1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\" " + in + " " + (dir / "m.ply").string())
          .exit_code,
      0);
  EXPECT_GT(signed_volume(read_mesh(dir / "m.ply")), 0.0);
  // A frame code: RAS input written in LPS.
  ASSERT_EQ(run_cranio("mesh transform --frame RAS " + in + " " + (dir / "ras.ply").string()).exit_code, 0);
  EXPECT_NEAR(read_mesh(dir / "ras.ply").V(5, 0), -s.V(5, 0), 1e-9);
  const RunResult bad = run_cranio("mesh transform --matrix \"1 2 3\" " + in + " " + (dir / "z.ply").string());
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("16 numbers"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "z.ply"));

  // clean: a stray triangle far away goes; the sphere stays whole.
  Mesh stray = s;
  stray.V.conservativeResize(s.V.rows() + 3, 3);
  stray.V.bottomRows(3) << 200, 0, 0, 201, 0, 0, 200, 1, 0;
  stray.colors.conservativeResize(s.V.rows() + 3, 3);
  stray.colors.bottomRows(3).setZero();
  stray.arrays.clear();
  stray.F.conservativeResize(s.F.rows() + 1, 3);
  const int n = static_cast<int>(s.V.rows());
  stray.F.bottomRows(1) << n, n + 1, n + 2;
  write_mesh(stray, dir / "stray.ply");
  const RunResult cl = run_cranio("--json " + (dir / "s.json").string() + " mesh clean " +
                                  (dir / "stray.ply").string() + " " + (dir / "clean.ply").string());
  ASSERT_EQ(cl.exit_code, 0) << cl.err;
  EXPECT_EQ(read_mesh(dir / "clean.ply").V.rows(), s.V.rows());
  EXPECT_EQ(summary(dir)["report"]["components_removed"], 1);
}

TEST(MeshCommands, OuterShellDropsAnInnerSphere) {
  ScratchDir dir;
  const Mesh outer = icosphere(50.0, 12).mesh, inner = icosphere(30.0, 8).mesh;
  Mesh both = outer;
  both.V.conservativeResize(outer.V.rows() + inner.V.rows(), 3);
  both.V.bottomRows(inner.V.rows()) = inner.V;
  both.F.conservativeResize(outer.F.rows() + inner.F.rows(), 3);
  both.F.bottomRows(inner.F.rows()) = inner.F.array() + static_cast<int>(outer.V.rows());
  write_mesh(both, dir / "both.ply");
  const RunResult r = run_cranio("mesh outer-shell " + (dir / "both.ply").string() + " " + (dir / "o.ply").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mesh o = read_mesh(dir / "o.ply");
  EXPECT_EQ(o.F.rows(), outer.F.rows());
  EXPECT_GT(o.V.rowwise().norm().minCoeff(), 49.0);
}

}  // namespace
}  // namespace cranio::test
