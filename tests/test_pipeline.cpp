// The pipeline called in process (no binary): comparison with its outputs,
// atlas add, error roles mapped to files, the settings record.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <omp.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

cranio::Run quiet_run() {
  cranio::Run run;
  run.settings = resolve_settings("default", std::nullopt);
  return run;
}

HeadResult head(int vertices, const std::string& region = "none", double depth = 0.0, int seed = 1) {
  HeadOptions o;
  o.vertices = vertices;
  o.flatten_region = region;
  o.flatten_depth_mm = depth;
  o.seed = seed;
  return infant_head(o);
}

TEST(Pipeline, CompareWritesEveryOutputAndMetricsMatchTheResult) {
  ScratchDir dir;
  write_mesh(head(5000).clean, dir / "a.ply");
  write_mesh(head(5000, "left_anterior", 6.0).clean, dir / "b.ply");
  CompareRequest rq;
  rq.a = (dir / "a.ply").string();
  rq.b = (dir / "b.ply").string();
  rq.out_dir = dir / "out";
  cranio::Run run = quiet_run();
  run.source = "test";
  run.settings.compare_outputs.all = true;  // --outputs all
  const CompareRun r = run_compare(rq, run);
  for (const char* f : {"a_features.vtp", "b_features.vtp", "a_k1.ply", "b_K.ply", "dc_H.ply", "per_vertex.csv",
                        "a_normal_histogram.png", "metrics.json", "report.html", "config.toml"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  // metrics.json as read back holds the numbers of the returned result.
  const auto m = nlohmann::json::parse(read_file(dir / "out" / "metrics.json"));
  EXPECT_DOUBLE_EQ(m["b"]["AS"].get<double>(), r.comparison.b_scores.AS);
  EXPECT_DOUBLE_EQ(m["a"]["indices"]["cephalic_index"].get<double>(), r.comparison.a_indices.cephalic_index);
  EXPECT_DOUBLE_EQ(m["DS"]["0.25"]["mean"].get<double>(), r.comparison.changed.ds[0][2]);
  EXPECT_GT(r.comparison.changed.ds[0][2], 0.0);  // the flattening changed the surface
  // The file is to_json of the result, but for the step timings, which the
  // summary alone carries (they are complete only after the last output).
  nlohmann::json summary = r;
  ASSERT_TRUE(summary.contains("seconds"));
  EXPECT_GT(summary["seconds"]["total"].get<double>(), summary["seconds"]["compare"].get<double>());
  summary.erase("seconds");
  EXPECT_FALSE(m.contains("seconds"));
  EXPECT_EQ(m, summary);
  // The record resolves to the settings that ran.
  const Settings back = resolve_settings("default", dir / "out" / "config.toml");
  EXPECT_EQ(to_document(back, "x").sections, to_document(run.settings, "x").sections);
}

TEST(Pipeline, CompareErrorsNameTheFileOfTheSurfaceTheyBlame) {
  ScratchDir dir;
  Mesh metres = head(3000).clean;
  metres.V /= 1000.0;  // a head in metres
  write_mesh(head(3000).clean, dir / "good.ply");
  write_mesh(metres, dir / "metres.ply");
  for (const bool bad_is_a : {true, false}) {
    CompareRequest rq;
    rq.a = (dir / (bad_is_a ? "metres.ply" : "good.ply")).string();
    rq.b = (dir / (bad_is_a ? "good.ply" : "metres.ply")).string();
    rq.out_dir = dir / "out";
    // Declared as mm (by default a head in metres is recognised and scaled).
    cranio::Run run = quiet_run();
    run.settings.input.units = "mm";
    try {
      run_compare(rq, run);
      ADD_FAILURE() << "accepted a head in metres";
    } catch (const InputError& e) {
      EXPECT_EQ(e.context().file, (dir / "metres.ply").string());
      EXPECT_EQ(e.context().role, bad_is_a ? "a" : "b");
    }
    EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json"));
  }
}

TEST(Pipeline, AtlasAddMergesSurfacesIntoTheirBinAndRefusesARepeat) {
  ScratchDir dir;
  const std::string store = (dir / "store").string();
  cranio::Run run = quiet_run();
  run.settings.atlas.template_decimation = run.settings.atlas.member_decimation = decimated_to(2000);
  init_store(store, run.settings.atlas);
  for (int i = 0; i < 3; ++i) {
    HeadOptions o;
    o.vertices = 3000;
    o.seed = 10 + i;
    o.width_mm += 2.0 * i;
    write_mesh(infant_head(o).clean, dir / ("m" + std::to_string(i) + ".ply"));
    AtlasAddRequest rq;
    rq.store = store;
    rq.input = (dir / ("m" + std::to_string(i) + ".ply")).string();
    rq.age_months = 4.0;
    rq.sex = "F";
    const AtlasAddRun r = run_atlas_add(rq, run);
    EXPECT_EQ(r.result.bin, "F_3-6m");
    EXPECT_EQ(r.result.members, i + 1);
  }
  const std::vector<BinSummary> bins = list_store(store);
  ASSERT_EQ(bins.size(), 1u);
  EXPECT_EQ(bins[0].members, 3);
  AtlasAddRequest again{store, (dir / "m1.ply").string(), 4.0, "F", "", "", {}};
  EXPECT_THROW(run_atlas_add(again, run), InputError);
  EXPECT_EQ(list_store(store)[0].members, 3);
  // The same bytes under another name are the same scan.
  fs::copy_file(dir / "m2.ply", dir / "copy.ply");
  EXPECT_EQ(scan_content_hash((dir / "copy.ply").string(), nullptr),
            scan_content_hash((dir / "m2.ply").string(), nullptr));
}

TEST(Pipeline, AtlasAddNamesTheFileOfABadMember) {
  ScratchDir dir;
  const std::string store = (dir / "store").string();
  init_store(store);
  Mesh tiny = head(2000).clean;
  tiny.V /= 100.0;
  write_mesh(tiny, dir / "tiny.ply");
  AtlasAddRequest rq{store, (dir / "tiny.ply").string(), 4.0, "M", "", "", {}};
  try {
    run_atlas_add(rq, quiet_run());
    ADD_FAILURE() << "accepted a head in dm";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().file, rq.input);
    EXPECT_EQ(e.context().role, "member");
  }
}

TEST(Pipeline, RegisterErrorsNameTheFileOfThePointSet) {
  ScratchDir dir;
  write_mesh(head(2000).mesh, dir / "good.ply");
  write_file(dir / "three.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  RegisterRequest rq{(dir / "good.ply").string(), (dir / "three.obj").string(), dir / "out.ply", {}};
  try {
    run_register(rq, quiet_run());
    ADD_FAILURE() << "registered three points";
  } catch (const InputError& e) {
    EXPECT_EQ(e.context().file, rq.fixed);
    EXPECT_EQ(e.context().role, "fixed");
  }
}

TEST(Pipeline, RuntimeThreadsApplyToTheProcess) {
  // [runtime] threads is the one place the thread count is set (the app
  // calls apply_runtime once at start); 0 leaves OpenMP's default.
  const int before = omp_get_max_threads();
  RuntimeOptions r;
  r.threads = 1;
  apply_runtime(r);
  EXPECT_EQ(omp_get_max_threads(), 1);
  r.threads = 0;
  apply_runtime(r);
  EXPECT_EQ(omp_get_max_threads(), 1);  // unchanged
  r.threads = -2;
  EXPECT_THROW(apply_runtime(r), ConfigError);
  r.threads = before;
  apply_runtime(r);
}

TEST(Pipeline, OrientationCodesPlaceSurfacesInLps) {
  // A head in LPS, written in other frames, comes back to LPS exactly, with
  // its faces outward (positive enclosed volume) for left-handed codes too.
  const Mesh lps = head(3000).clean;
  const double volume = signed_volume(lps);
  struct Code {
    const char* code;
    Eigen::Matrix3d to_code;  // LPS -> the code's frame
  };
  Eigen::Matrix3d ras, lsa, las;
  ras << -1, 0, 0, 0, -1, 0, 0, 0, 1;
  lsa << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // x left, y superior, z anterior
  las << 1, 0, 0, 0, -1, 0, 0, 0, 1;  // left-handed
  for (const Code& c :
       {Code{"LPS", Eigen::Matrix3d::Identity()}, Code{"ras", ras}, Code{"LSA", lsa}, Code{"las", las}}) {
    Mesh in = lps;
    in.V = lps.V * c.to_code.transpose();
    if (c.to_code.determinant() < 0) in.F.col(1).swap(in.F.col(2));
    const PlacedSurface p = place_in_lps(in, c.code, nullptr, AutoFrameOptions{});
    EXPECT_LT((p.mesh.V - lps.V).cwiseAbs().maxCoeff(), 1e-12) << c.code;
    EXPECT_NEAR(signed_volume(p.mesh), volume, 1e-6 * volume) << c.code;
    EXPECT_EQ(p.mesh.frame, Frame::Lps);
  }
  for (const char* bad : {"LPX", "LLS", "LP", "lpsa", "xyz"}) EXPECT_THROW(orientation_to_lps(bad), InputError) << bad;
}

TEST(Pipeline, FeaturesTakeAnInputFrame) {
  ScratchDir dir;
  const Mesh lps = head(3000).clean;
  Mesh ras = lps;
  ras.V.col(0) *= -1.0;
  ras.V.col(1) *= -1.0;
  write_mesh(ras, dir / "ras.ply");
  FeaturesRequest rq;
  rq.input = (dir / "ras.ply").string();
  rq.frame.frame = "RAS";
  rq.output = dir / "f.vtp";
  const FeaturesRun r = run_features(rq, quiet_run());
  EXPECT_LT((r.mesh.V - lps.V).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(read_mesh(dir / "f.vtp").frame, Frame::Lps);
}

}  // namespace
}  // namespace cranio::test
