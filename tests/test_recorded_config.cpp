// The recorded .config.toml is what ran: every flag that
// overrides a setting is read back from the record, and a re-run with
// --config <record> and no flags reproduces the numeric outputs byte for byte.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/synth.h>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

ConfigValue recorded(const fs::path& record, const std::string& section, const std::string& key) {
  const ConfigDocument doc = parse_config(read_file(record), record.string());
  EXPECT_TRUE(doc.sections.count(section)) << section;
  EXPECT_TRUE(doc.sections.at(section).count(key)) << section << "." << key;
  return doc.sections.at(section).at(key);
}

std::string text(const ConfigValue& v) {
  return std::get<std::string>(v);
}
double number(const ConfigValue& v) {
  return std::holds_alternative<std::int64_t>(v) ? static_cast<double>(std::get<std::int64_t>(v)) : std::get<double>(v);
}

void write_head_pair(const ScratchDir& dir) {
  HeadOptions o;
  o.vertices = 1500;
  const HeadResult h = infant_head(o);
  write_mesh(h.mesh, dir / "moving.ply");
  write_mesh(transformed(h.mesh, random_similarity({20.0, 10.0, 0.95, 1.05}, 5)), dir / "fixed.ply");
}

TEST(RecordedConfig, RegisterFlagsAreRecordedAndTheRecordReproducesTheRun) {
  ScratchDir dir;
  write_head_pair(dir);
  ASSERT_EQ(run_cranio("register moving.ply fixed.ply -o m1.ply --mode nonrigid", dir.path()).exit_code, 0);
  EXPECT_EQ(text(recorded(dir / "m1.ply.config.toml", "registration", "mode")), "nonrigid");
  ASSERT_EQ(run_cranio("register moving.ply fixed.ply -o s.ply --mode affine --starts 3", dir.path()).exit_code, 0);
  EXPECT_EQ(text(recorded(dir / "s.ply.config.toml", "registration", "mode")), "affine");
  EXPECT_EQ(number(recorded(dir / "s.ply.config.toml", "registration", "starts")), 3.0);
  // The preset is a flag too: the thesis's values are what ran.
  ASSERT_EQ(run_cranio("--preset thesis register moving.ply fixed.ply -o t.ply", dir.path()).exit_code, 0);
  EXPECT_EQ(number(recorded(dir / "t.ply.config.toml", "registration.nonrigid", "lambda")), 3.0);
  EXPECT_NE(read_file(dir / "t.ply.config.toml").find("preset thesis"), std::string::npos);

  const RunResult again = run_cranio("--config m1.ply.config.toml register moving.ply fixed.ply -o m2.ply", dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_file(dir / "m1.ply"), read_file(dir / "m2.ply"));
  EXPECT_EQ(text(recorded(dir / "m2.ply.config.toml", "registration", "mode")), "nonrigid");
}

TEST(RecordedConfig, SurfaceFlagsAreRecordedAndTheRecordReproducesTheRun) {
  ScratchDir dir;
  ASSERT_EQ(run_cranio("phantom ct -o ph --size 96 96 60 --spacing 2 2 2.5 --noise 5 --seed 4 --no-table --tilt 5",
                       dir.path())
                .exit_code,
            0);
  const fs::path ph = dir / "ph" / "config.toml";
  EXPECT_EQ(number(recorded(ph, "synth.ct", "columns")), 96.0);
  EXPECT_EQ(number(recorded(ph, "synth.ct", "slices")), 60.0);
  EXPECT_EQ(std::get<std::vector<double>>(recorded(ph, "synth.ct", "spacing_mm")), (std::vector<double>{2, 2, 2.5}));
  EXPECT_EQ(number(recorded(ph, "synth.ct", "noise_hu")), 5.0);
  EXPECT_EQ(number(recorded(ph, "synth.ct", "seed")), 4.0);
  EXPECT_EQ(number(recorded(ph, "synth.ct", "tilt_deg")), 5.0);
  EXPECT_FALSE(std::get<bool>(recorded(ph, "synth.ct", "table")));

  const RunResult r = run_cranio("surface ph -o s1.ply --threshold -300 --allow-modality MR", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path rec = dir / "s1.ply.config.toml";
  EXPECT_EQ(number(recorded(rec, "segmentation", "lower")), -300.0);
  EXPECT_EQ(text(recorded(rec, "segmentation", "units")), "hu");
  EXPECT_EQ(text(recorded(rec, "dicom", "allowed_modalities")), "CT,MR");
  const RunResult again = run_cranio("--config s1.ply.config.toml surface ph -o s2.ply", dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_file(dir / "s1.ply"), read_file(dir / "s2.ply"));
  EXPECT_EQ(number(recorded(dir / "s2.ply.config.toml", "segmentation", "lower")), -300.0);
}

TEST(RecordedConfig, CompareRecordReproducesTheNumbers) {
  ScratchDir dir;
  HeadOptions o;
  o.vertices = 3000;
  write_mesh(infant_head(o).clean, dir / "a.ply");
  o.flatten_region = "right_posterior";
  o.flatten_depth_mm = 5.0;
  write_mesh(infant_head(o).clean, dir / "b.ply");
  // --outputs all is recorded: the second run writes the same files from config.toml alone.
  ASSERT_EQ(run_cranio("--preset thesis compare a.ply b.ply -o out1 --outputs all", dir.path()).exit_code, 0);
  const RunResult again = run_cranio("--config out1/config.toml compare a.ply b.ply -o out2", dir.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* f : {"per_vertex.csv", "a_features.vtp", "b_features.vtp", "dc_H.ply"})
    EXPECT_EQ(read_file(dir / "out1" / f), read_file(dir / "out2" / f)) << f;
  auto numbers = [&](const char* out) {
    nlohmann::json m = nlohmann::json::parse(read_file(dir / out / "metrics.json"));
    m["registration"].erase("seconds");  // wall-clock time, not a result
    for (auto& l : m["registration"]["levels"]) l.erase("seconds");
    return m;
  };
  EXPECT_EQ(numbers("out1"), numbers("out2"));
}

}  // namespace
}  // namespace cranio::test
