// Files as they arrive from scanners and archives: CT series whose slice
// spacing changes part-way, surfaces in metres or centimetres, textured
// captures, and output names checked before the work (docs/segmentation.md,
// docs/conventions.md "Units", docs/mesh-tools.md "Textures").
#include <gtest/gtest.h>

#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>
#include <cranio/segmentation.h>
#include <cranio/synth.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>

#include "ct_cases.h"
#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

// A sequential head protocol: 1 mm slices through the skull base, then
// 2 mm to the vertex, with an 18.5 degree gantry tilt (slices tilted,
// stepping foot-head), as the series was taken.
CtPhantomOptions sequential_options() {
  CtPhantomOptions o;
  o.gantry_tilt_deg = 18.5;
  o.slice_runs = {41, 1, 60, 2};  // planes 0-40 1 mm apart, then 59 more slices 2 mm apart: up to plane 158
  return o;
}

struct SkinError {
  double mean = 0.0, p99 = 0.0;
};

SkinError skin_error(const Mesh& m, const CtPhantomTruth& truth) {
  std::vector<double> d(static_cast<std::size_t>(m.V.rows()));
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) d[static_cast<std::size_t>(v)] = truth.skin_distance(m.V.row(v));
  std::sort(d.begin(), d.end());
  return {std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size()),
          d[static_cast<std::size_t>(0.99 * static_cast<double>(d.size()))]};
}

nlohmann::json read_json(const fs::path& p) {
  return nlohmann::json::parse(read_file(p));
}

TEST(SliceSpacing, SequentialTiltedSeriesIsResampledToTheAnalyticSkin) {
  ScratchDir dir;
  const CtPhantomOptions o = sequential_options();
  const CtPhantom p = ct_phantom(o);
  DicomWriteOptions w;
  w.slice_indices = phantom_slice_indices(o);
  ASSERT_EQ(w.slice_indices.size(), 100u);
  write_dicom_series(p.hu, (dir / "ct").string(), w);
  const CtRun r = run_ct_pipeline((dir / "ct").string());
  const SliceSpacing& s = r.read.slice_spacing;
  EXPECT_TRUE(s.resampled);
  EXPECT_NEAR(s.min_mm, 1.0, 1e-3);
  EXPECT_NEAR(s.max_mm, 2.0, 1e-3);
  EXPECT_EQ(s.runs, 2);
  EXPECT_EQ(s.source_slices, 100);
  EXPECT_NEAR(s.grid_mm, 1.0, 1e-3);
  EXPECT_EQ(r.read.volume.size[2], 159);
  ASSERT_EQ(r.read.warnings.size(), 1u);
  EXPECT_NE(r.read.warnings[0].find("resampled"), std::string::npos);
  EXPECT_NEAR(r.read.gantry_tilt_deg, 18.5, 1e-3);
  // The grid steps foot-head, as the slices do.
  EXPECT_NEAR(r.read.volume.direction.col(2).dot(Eigen::Vector3d::UnitZ()), 1.0, 1e-6);
  const SkinError e = skin_error(r.surface.mesh, p.truth);
  std::printf("sequential tilted series: %lld vertices, mean |d| %.4f mm, p99 %.4f mm\n",
              static_cast<long long>(r.surface.mesh.V.rows()), e.mean, e.p99);
  // The bounds of the evenly spaced series (CtSurface.PhantomMatchesAnalyticSkin).
  EXPECT_LE(e.mean, 0.25);
  EXPECT_LE(e.p99, 0.8);
}

TEST(SliceSpacing, ResampleStepComesFromTheSettings) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.columns = o.rows = 96;
  o.slices = 60;
  o.spacing_mm = {2.0, 2.0, 1.0};
  o.slice_runs = {11, 2, 10, 4};
  write_dicom_series(ct_phantom(o).hu, (dir / "ct").string(), {.slice_indices = phantom_slice_indices(o)});
  ReadOptions ro;
  ro.resample_spacing_mm = 1.5;
  const VolumeRead r = read_volume((dir / "ct").string(), ro);
  // 20 + 36 = 56 mm in steps of at most 1.5 mm ending on the last slice.
  EXPECT_EQ(r.volume.size[2], 39);
  EXPECT_NEAR(r.volume.spacing[2], 56.0 / 38.0, 1e-6);
  EXPECT_NEAR(r.slice_spacing.max_mm, 4.0, 1e-3);
  EXPECT_EQ(r.slice_spacing.runs, 2);
}

TEST(SliceSpacing, MissingSliceIsRefusedNamingTheGapAndReadWithAllowGaps) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.columns = o.rows = 64;
  o.slices = 30;
  o.spacing_mm = {2.8, 2.8, 5.0};
  const CtPhantom p = ct_phantom(o);
  DicomWriteOptions w;
  w.random_file_names = false;
  for (int k = 0; k < 30; ++k)
    if (k != 14) w.slice_indices.push_back(k);
  write_dicom_series(p.hu, (dir / "ct").string(), w);
  const fs::path out = dir / "head.ply";
  const RunResult bad = run_cranio("surface '" + (dir / "ct").string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(bad.exit_code, 3) << bad.err;
  EXPECT_NE(bad.err.find("a slice is missing: gap of 10 mm between slice_0013.dcm and slice_0015.dcm"),
            std::string::npos)
      << bad.err;
  EXPECT_NE(bad.err.find("--allow-gaps"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(out));
  const RunResult ok = run_cranio("surface '" + (dir / "ct").string() + "' -o '" + out.string() +
                                  "' --allow-gaps --json '" + (dir / "s.json").string() + "'");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.err.find("warning: slice spacing varies"), std::string::npos) << ok.err;
  const nlohmann::json j = read_json(dir / "s.json");
  EXPECT_EQ(j["slice_spacing"]["resampled"], true);
  EXPECT_EQ(j["slice_spacing"]["gaps_interpolated"], 1);
  EXPECT_NEAR(j["slice_spacing"]["min"].get<double>(), 5.0, 1e-3);
  EXPECT_NEAR(j["slice_spacing"]["max"].get<double>(), 10.0, 1e-3);
  EXPECT_EQ(j["volume"]["dimensions"][2], 30);
  // The flag is recorded with the setting it set.
  EXPECT_NE(read_file(dir / "head.ply.config.toml").find("allow_gaps = true"), std::string::npos);
}

TEST(SliceSpacing, SpacingWithoutRunsIsRefused) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.columns = o.rows = 64;
  o.slices = 40;
  o.spacing_mm = {2.8, 2.8, 1.0};
  DicomWriteOptions w;
  w.slice_indices = {0, 2, 5, 9, 14, 20, 27, 35};  // every step different
  write_dicom_series(ct_phantom(o).hu, (dir / "ct").string(), w);
  try {
    (void)read_volume((dir / "ct").string());
    FAIL() << "an irregular series was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("form no runs of even spacing"), std::string::npos) << e.what();
  }
}

TEST(SliceSpacing, SurfaceCommandPrintsTheWarningAndRecordsTheSpacing) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.columns = o.rows = 96;
  o.slices = 80;
  o.spacing_mm = {2.0, 2.0, 1.0};
  o.slice_runs = {21, 2, 10, 4};
  o.gantry_tilt_deg = 15.0;
  write_dicom_series(ct_phantom(o).hu, (dir / "ct").string(), {.slice_indices = phantom_slice_indices(o)});
  const RunResult r = run_cranio("surface '" + (dir / "ct").string() + "' -o '" + (dir / "h.vtp").string() +
                                 "' --json '" + (dir / "s.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("cranio: warning: slice spacing varies from 2 to 4 mm (2 runs)"), std::string::npos) << r.err;
  const nlohmann::json j = read_json(dir / "s.json");
  EXPECT_EQ(j["slice_spacing"]["resampled"], true);
  EXPECT_EQ(j["slice_spacing"]["runs"], 2);
  EXPECT_NEAR(j["volume"]["gantry_tilt_deg"].get<double>(), 15.0, 1e-3);
  ASSERT_EQ(j["warnings"].size(), 1u);
}

// A real whole-head T1 MRI (Siemens, 176 sagittal 1 mm slices) read as the
// CT chain reads a head: a complete head with its face, evenly spaced, no
// identifier in the summary.
TEST(SliceSpacing, ARealWholeHeadMriSeriesGivesACompleteHead) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  const fs::path mri = shared_data() / "real-scans" / "mri_t1_mprage_trio_dicom";
  const RunResult r = run_cranio("surface '" + mri.string() + "' -o '" + (dir / "head.ply").string() +
                                 "' --allow-modality MR --threshold 80 --json '" + (dir / "s.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string text = read_file(dir / "s.json");
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["slice_spacing"]["resampled"], false);
  EXPECT_NEAR(j["slice_spacing"]["min"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["slice_spacing"]["max"].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(j["slice_spacing"]["source_slices"], 176);
  for (const char* id : {"Rorden", "19701112", "20100723"}) EXPECT_EQ(text.find(id), std::string::npos) << id;
  const Mesh m = read_mesh(dir / "head.ply");
  const MeshInfo info = mesh_info(m);
  EXPECT_EQ(info.components, 1);
  EXPECT_EQ(info.non_manifold_edges, 0);
  const Eigen::RowVector3d extent = m.V.colwise().maxCoeff() - m.V.colwise().minCoeff();
  std::printf("real T1 MRI head: %lld vertices, extent %.1f x %.1f x %.1f mm\n", static_cast<long long>(m.V.rows()),
              extent[0], extent[1], extent[2]);
  // An adult head with face and neck: 150-260 mm along each axis.
  EXPECT_GT(extent.minCoeff(), 150.0);
  EXPECT_LT(extent.maxCoeff(), 260.0);
}

// ---------------------------------------------------------------------------
// Units

fs::path fran() {
  return shared_data() / "real-scans" / "fran_laser_face_m" / "fran_cut.vtk";
}

TEST(Units, AMetreScanIsScaledToMillimetresByEveryCommand) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  const Mesh raw = read_mesh(fran());
  const double across_m = (raw.V.colwise().maxCoeff() - raw.V.colwise().minCoeff()).norm();
  ASSERT_GT(across_m, 0.08);
  ASSERT_LT(across_m, 0.45);
  const RunResult f = run_cranio("features '" + fran().string() + "' -o '" + (dir / "f.vtp").string() + "' --json '" +
                                 (dir / "f.json").string() + "'");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_NE(f.err.find("fran_cut.vtk: read in metres"), std::string::npos) << f.err;
  EXPECT_NE(f.err.find("scaled by 1000 to mm"), std::string::npos) << f.err;
  const nlohmann::json j = read_json(dir / "f.json");
  EXPECT_EQ(j["input_units"]["units"], "m");
  EXPECT_EQ(j["input_units"]["scale_to_mm"], 1000.0);
  // The area is a face's (about 300 cm^2), not 0.03 mm^2.
  EXPECT_GT(j["area_mm2"].get<double>(), 1e4);
  EXPECT_LT(j["area_mm2"].get<double>(), 1e5);
  const Mesh out = read_mesh(dir / "f.vtp");
  EXPECT_NEAR((out.V.colwise().maxCoeff() - out.V.colwise().minCoeff()).norm(), 1000.0 * across_m, 1e-6);
  // mesh convert --units m writes the mm copy.
  ASSERT_EQ(
      run_cranio("mesh convert --units m '" + fran().string() + "' '" + (dir / "mm.ply").string() + "'").exit_code, 0);
  const Mesh mm = read_mesh(dir / "mm.ply");
  EXPECT_LE((mm.V - 1000.0 * raw.V).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NE(read_file(dir / "mm.ply.config.toml").find("units = \"m\""), std::string::npos);
}

TEST(Units, CentimetresAreRecognisedAndMillimetresStay) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  const fs::path face = shared_data() / "real-scans" / "di3d_composite_face" / "m18_composite.ply";
  Mesh cm = read_mesh(face);
  cm.V /= 10.0;
  write_mesh(cm, dir / "cm.ply");
  const RunResult c =
      run_cranio("mesh info '" + (dir / "cm.ply").string() + "' --json '" + (dir / "c.json").string() + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(read_json(dir / "c.json")["input_units"]["units"], "cm");
  const RunResult m = run_cranio("mesh info '" + face.string() + "' --json '" + (dir / "m.json").string() + "'");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(read_json(dir / "m.json")["input_units"]["units"], "mm");
  EXPECT_EQ(m.err.find("scaled"), std::string::npos) << m.err;
  const double area_cm = read_json(dir / "c.json")["area_mm2"].get<double>();
  const double area_mm = read_json(dir / "m.json")["area_mm2"].get<double>();
  EXPECT_NEAR(area_cm, area_mm, 1e-6 * area_mm);
}

TEST(Units, ASurfaceHeadSizedInNoUnitIsRefusedNamingTheFlag) {
  ScratchDir dir;
  write_mesh(icosphere(2.0, 4).mesh, dir / "pea.ply");  // 6.9 across: 6.9 mm, 69 mm or 6.9 m, none a head
  const RunResult r = run_cranio("features '" + (dir / "pea.ply").string() + "' -o '" + (dir / "f.vtp").string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("--units"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "f.vtp"));
  // Declared, it is read as it is.
  EXPECT_EQ(run_cranio("mesh info --units mm '" + (dir / "pea.ply").string() + "'").exit_code, 0);
}

TEST(Units, CompareReadsAMetreScanAsTheMillimetreOne) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  ASSERT_EQ(
      run_cranio("mesh convert --units m '" + fran().string() + "' '" + (dir / "mm.ply").string() + "'").exit_code, 0);
  const RunResult r = run_cranio("compare '" + fran().string() + "' '" + (dir / "mm.ply").string() + "' -o '" +
                                 (dir / "cmp").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json m = read_json(dir / "cmp" / "metrics.json");
  EXPECT_EQ(m["input_units"]["a"]["units"], "m");
  EXPECT_EQ(m["input_units"]["b"]["units"], "mm");
  EXPECT_LT(m["registration"]["rms"].get<double>(), 0.01);
  // Declared as mm, the metre scan is refused as not head-sized.
  const RunResult mm = run_cranio("compare --units mm '" + fran().string() + "' '" + (dir / "mm.ply").string() +
                                  "' -o '" + (dir / "cmp2").string() + "'");
  EXPECT_EQ(mm.exit_code, 3) << mm.err;
}

// ---------------------------------------------------------------------------
// Textures

// Fran's laser scan as a textured OBJ in mm: OBJ + MTL + PNG.
fs::path textured_fran(const ScratchDir& dir) {
  const fs::path png = fran().parent_path() / "fran_cut.png";
  const RunResult r = run_cranio("mesh convert --texture '" + png.string() + "' '" + fran().string() + "' '" +
                                 (dir / "fran.obj").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir / "fran.obj";
}

// Each face corner's uv in `out` equals the uv of the same corner position
// in `in`; with `cut`, corners at new positions (a crop's cut edge) are
// counted instead and must stay within the input's uv range.
void expect_same_uv(const Mesh& in, const Mesh& out, bool cut = false) {
  ASSERT_TRUE(out.has_texture());
  std::map<std::array<double, 3>, Eigen::RowVector2d> uv_at;
  for (Eigen::Index f = 0; f < in.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const auto p = in.V.row(in.F(f, c));
      uv_at[{p[0], p[1], p[2]}] = in.texture.UV.row(in.texture.FUV(f, c));
    }
  double worst = 0.0;
  long long fresh = 0;
  const Eigen::RowVector2d lo = in.texture.UV.colwise().minCoeff(), hi = in.texture.UV.colwise().maxCoeff();
  for (Eigen::Index f = 0; f < out.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const auto p = out.V.row(out.F(f, c));
      const Eigen::RowVector2d uv = out.texture.UV.row(out.texture.FUV(f, c));
      const auto it = uv_at.find({p[0], p[1], p[2]});
      if (it == uv_at.end()) {
        ASSERT_TRUE(cut) << "a corner at a new position";
        ++fresh;
        EXPECT_TRUE((uv.array() >= lo.array() - 1e-12).all() && (uv.array() <= hi.array() + 1e-12).all());
        continue;
      }
      worst = std::max(worst, (it->second - uv).cwiseAbs().maxCoeff());
    }
  EXPECT_LE(worst, 1e-12);
  if (cut) {
    EXPECT_GT(fresh, 0);
  }
}

TEST(Textures, ALaserScanWithItsImageBecomesATexturedObj) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  const fs::path obj = textured_fran(dir);
  EXPECT_TRUE(fs::exists(dir / "fran.mtl"));
  EXPECT_TRUE(fs::exists(dir / "fran.png"));
  EXPECT_EQ(read_file(dir / "fran.png"), read_file(fran().parent_path() / "fran_cut.png"));
  const Mesh raw = read_mesh(fran());
  const Mesh m = read_mesh(obj);
  ASSERT_TRUE(m.has_texture());
  EXPECT_EQ(m.texture.image_extension, ".png");
  ASSERT_EQ(m.V.rows(), raw.V.rows());
  EXPECT_LE((m.texture.UV - raw.texture.UV).cwiseAbs().maxCoeff(), 1e-6);
  // The colours sampled from the photograph: skin tones, not black.
  ASSERT_TRUE(m.has_colors());
  EXPECT_GT(m.colors.cast<double>().col(0).mean(), 60.0);
}

TEST(Textures, ToolsThatKeepTheFacesKeepTheTexture) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  const fs::path obj = textured_fran(dir);
  const Mesh in = read_mesh(obj);
  const std::string src = "'" + obj.string() + "' ";
  const double zmid = 0.5 * (in.V.col(2).minCoeff() + in.V.col(2).maxCoeff());
  const std::vector<std::pair<std::string, std::string>> tools = {
      {"convert", "mesh convert " + src},
      {"clean", "mesh clean " + src},
      {"crop", "mesh crop --plane 0,0," + std::to_string(zmid) + ",0,0,1 " + src},
      {"transform", "mesh transform --matrix \"0 1 0 5 1 0 0 0 0 0 1 0 0 0 0 1\" " + src},
      {"smooth", "mesh smooth " + src},
      {"outer-shell", "mesh outer-shell " + src},
  };
  for (const auto& [name, args] : tools) {
    const fs::path out = dir / (name + "_out.obj");
    const RunResult r =
        run_cranio("--json '" + (dir / (name + ".json")).string() + "' " + args + "'" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_EQ(read_json(dir / (name + ".json"))["texture"], "kept") << name;
    EXPECT_TRUE(fs::exists(dir / (name + "_out.mtl"))) << name;
    EXPECT_TRUE(fs::exists(dir / (name + "_out.png"))) << name;
    const Mesh m = read_mesh(out);
    ASSERT_TRUE(m.has_texture()) << name;
    if (name == "convert" || name == "clean" || name == "crop" || name == "outer-shell") {
      expect_same_uv(in, m, name == "crop");
    } else {
      // Moved vertices: the faces are the input's (a mirror reverses their
      // corners), each vertex of a face with the uv it had there.
      ASSERT_EQ(m.F.rows(), in.F.rows()) << name;
      double worst = 0.0;
      for (Eigen::Index f = 0; f < m.F.rows(); ++f)
        for (int c = 0; c < 3; ++c)
          for (int d = 0; d < 3; ++d)
            if (in.F(f, d) == m.F(f, c))
              worst = std::max(worst, (m.texture.UV.row(m.texture.FUV(f, c)) - in.texture.UV.row(in.texture.FUV(f, d)))
                                          .cwiseAbs()
                                          .maxCoeff());
      EXPECT_LE(worst, 1e-12) << name;
    }
    if (name == "crop") {
      EXPECT_LT(m.F.rows(), in.F.rows());
    }
  }
}

TEST(Textures, DecimationAndHoleFillingBakeTheTextureAndSaySo) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  const fs::path obj = textured_fran(dir);
  const Mesh in = read_mesh(obj);
  for (const std::string args : {"mesh decimate --vertices 1000 ", "mesh fill-holes "}) {
    const fs::path out = dir / "baked.ply";
    const RunResult r =
        run_cranio(args + "'" + obj.string() + "' '" + out.string() + "' --json '" + (dir / "b.json").string() + "'");
    ASSERT_EQ(r.exit_code, 0) << args << r.err;
    const std::string texture = read_json(dir / "b.json")["texture"];
    EXPECT_NE(texture.find("baked into the vertex colours"), std::string::npos) << args << texture;
    EXPECT_NE(r.err.find("texture baked"), std::string::npos) << args << r.err;
    const Mesh m = read_mesh(out);
    ASSERT_TRUE(m.has_colors());
    // Each output vertex has the colour of the input vertex at its position.
    const KdTree tree(in.V);
    double worst = 0.0;
    for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
      const Eigen::Vector3d q = m.V.row(v).transpose();
      const auto [nearest, d2] = tree.nearest(q.data());
      if (d2 > 1e-12) continue;  // a vertex the hole filling added
      worst = std::max(worst,
                       (m.colors.row(v).cast<double>() - in.colors.row(nearest).cast<double>()).cwiseAbs().maxCoeff());
    }
    EXPECT_EQ(worst, 0.0) << args;
  }
}

TEST(Textures, TheReportShowsTheCaptureAsPhotographed) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  const fs::path obj = textured_fran(dir);
  const RunResult r =
      run_cranio("compare '" + obj.string() + "' '" + obj.string() + "' -o '" + (dir / "cmp").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = read_file(dir / "cmp" / "report.html");
  EXPECT_NE(html.find("\"photo\":{"), std::string::npos);
  EXPECT_NE(html.find("data:image/jpeg;base64,"), std::string::npos);
  // No input file name reaches the page.
  EXPECT_EQ(html.find("fran.obj"), std::string::npos);
  EXPECT_EQ(html.find("fran_cut"), std::string::npos);
  check_in_chromium("photo", dir / "cmp" / "report.html", {}, dir / "browser.log");
}

// ---------------------------------------------------------------------------
// Fail fast

TEST(FailFast, BadOutputNamesAreRefusedBeforeAnyWork) {
  if (!has_shared_data()) GTEST_SKIP() << "../shared/data is missing";
  ScratchDir dir;
  const std::string face = (shared_data() / "real-scans" / "di3d_composite_face" / "m18_composite.ply").string();
  const std::string ct = (shared_data() / "headsq" / "headsq.nhdr").string();
  const std::vector<std::string> bad = {
      "features '" + face + "' -o name_without_extension",
      "features '" + face + "' -o f.xyz",
      "features '" + face + "' -o no_such_folder/f.vtp",
      "features '" + face + "' -o f.vtp --csv f.txt",
      "surface '" + ct + "' -o head",
      "mesh decimate --vertices 1000 '" + face + "' out",
      "register '" + face + "' '" + face + "' -o moved",
      "compare '" + face + "' '" + face + "' -o " + (dir / "afile").string() + "/sub",
      "features no_such_input.ply -o f.vtp",
  };
  write_file(dir / "afile", "a file where a folder should be\n");
  for (const std::string& args : bad) {
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = run_cranio(args, dir.path());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 3) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    // Before the work: the input was not even read (no units line, no frame).
    EXPECT_EQ(r.err.find("read in"), std::string::npos) << args << ": " << r.err;
    EXPECT_LT(seconds, 5.0) << args;
  }
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().filename(), "afile") << "an output was written: " << entry.path();
}

}  // namespace
}  // namespace cranio::test
