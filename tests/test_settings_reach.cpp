// Every nested stage takes its options from its own node of the settings
// tree: a value the stage rejects, set in that node alone, stops the command
// that runs it, and the recorded config of a good run lists every node with
// the values that ran.
#include <gtest/gtest.h>

#include <cranio/io.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>

#include "test_support.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

// One node and a value its stage rejects; `says` is part of the error line.
struct Case {
  const char* section;
  const char* line;
  const char* says;
};

void write_heads(const ScratchDir& dir) {
  HeadOptions o;
  o.vertices = 2500;
  o.face = true;
  write_mesh(infant_head(o).clean, dir / "a.ply");
  o.flatten_region = "right_posterior";
  o.flatten_depth_mm = 4.0;
  write_mesh(infant_head(o).clean, dir / "b.ply");
}

// Runs `args` with `c` as the whole config file: it must fail, say why, and
// leave no output folder behind.
void expect_refused(const ScratchDir& dir, const std::string& args, const Case& c) {
  write_file(dir / "bad.toml", std::string("[") + c.section + "]\n" + c.line + "\n");
  fs::remove_all(dir / "out");
  const RunResult r = run_cranio("--config bad.toml " + args, dir.path());
  EXPECT_NE(r.exit_code, 0) << c.section << ": " << c.line << " did not reach its stage";
  EXPECT_NE(r.err.find(c.says), std::string::npos) << c.section << ": " << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "metrics.json")) << c.section;
}

TEST(SettingsReach, EveryNodeOfTheAutomaticFrameAndTheComparisonReachesItsStage) {
  ScratchDir dir;
  write_heads(dir);
  const std::string auto_frame = "compare a.ply b.ply -o out --input-frame auto --accept-low-confidence";
  for (const Case& c : {Case{"frame.coarse", "outlier_weight = 1.5", "outlier_weight"},
                        Case{"frame.coarse.acceleration", "truncation = 2.0", "truncation"},
                        Case{"frame.mirror.cpd.extrapolation", "overrelax_max_wait = -1", "overrelax_max_wait"},
                        Case{"frame.refine", "huber_k = -1.0", "huber_k"},
                        Case{"frame.mirror.cpd", "outlier_weight = 1.5", "outlier_weight"},
                        Case{"frame.mirror.refine", "huber_k = -1.0", "huber_k"},
                        Case{"frame.anatomy.mirror.cpd", "outlier_weight = 1.5", "outlier_weight"},
                        Case{"frame.anatomy.mirror.refine", "huber_k = -1.0", "huber_k"},
                        Case{"frame.face_cut", "bin_mm = -1.0", "face cut"},
                        Case{"frame.face_cut.cleanup", "min_component_fraction = 2.0", "min_component_fraction"}})
    expect_refused(dir, auto_frame, c);
  for (const Case& c : {Case{"compare.curvature", "beta = -1.0", "beta"},
                        Case{"compare.curvature", "thresholds = [0.5, 1.5]", "thresholds"},
                        Case{"compare.histogram", "azimuth_bins = 11", "azimuth_bins"},
                        Case{"compare.sectors", "reach_deg = 100.0", "reach_deg"},
                        Case{"compare.registration.acceleration", "coarse_points = 2", "coarse_points"},
                        Case{"compare.registration.anneal", "steps = -1", "steps"}})
    expect_refused(dir, "compare a.ply b.ply -o out", c);
  expect_refused(dir, "compare a.ply b.ply -o out", {"compare.decimation", "target_vertices = 50", "target_vertices"});
  expect_refused(dir, "compare a.ply b.ply -o out",
                 {"compare.decimation", "target_vertices = 2000\nmax_error = 0.0", "max_error"});
  expect_refused(dir, "compare a.ply b.ply -o out",
                 {"report.html.decimation", "target_vertices = 500", "display decimation"});
  expect_refused(dir, "compare a.ply b.ply -o out", {"report.html.decimation", "max_error = -1.0", "max_error"});
}

TEST(SettingsReach, EveryNodeOfTheAtlasMergeReachesItsStage) {
  ScratchDir dir;
  write_heads(dir);
  // The face-cut nodes are fixed when the store is made, so init reads them too.
  // A bin keeps the parameters it was built with, so a member's node is
  // set from the template on.
  const auto refused_add = [&](const Case& c, bool second) {
    write_file(dir / "bad.toml", std::string("[") + c.section + "]\n" + c.line + "\n");
    fs::remove_all(dir / "store");
    ASSERT_EQ(run_cranio("--config bad.toml atlas init store", dir.path()).exit_code, 0) << c.section;
    if (second) {
      const RunResult first = run_cranio("--config bad.toml atlas add store a.ply --age-months 4 --sex F", dir.path());
      ASSERT_EQ(first.exit_code, 0) << c.section << ": " << first.err;
    }
    const RunResult r = run_cranio("--config bad.toml atlas add store b.ply --age-months 4 --sex F", dir.path());
    EXPECT_NE(r.exit_code, 0) << c.section << ": " << c.line << " did not reach its stage";
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.section << ": " << r.err;
  };
  refused_add({"atlas.template_decimation", "target_vertices = 50", "target_vertices"}, false);
  refused_add({"atlas.member_decimation", "target_vertices = 50", "target_vertices"}, true);
  refused_add({"atlas.face_plane.cpd", "outlier_weight = 1.5", "outlier_weight"}, false);
  refused_add({"atlas.face_plane.refine", "huber_k = -1.0", "huber_k"}, false);
  refused_add({"atlas.face_cut.cleanup", "min_component_fraction = 2.0", "min_component_fraction"}, false);
}

TEST(SettingsReach, TheRecordListsEveryNodeWithTheValuesThatRan) {
  ScratchDir dir;
  write_heads(dir);
  // One changed key per nested node: the record must carry each, and every
  // other key at the preset's value.
  const std::string config =
      "[frame.coarse]\nmax_iterations = 21\n[frame.refine]\nmax_iterations = 31\n"
      "[frame.mirror]\ncpd_points = 1900\n[frame.mirror.cpd]\nmax_iterations = 199\n"
      "[frame.mirror.refine]\ntukey_c = 4.5\n[frame.anatomy.mirror.cpd]\nmax_iterations = 198\n"
      "[frame.face_cut.cleanup]\nmin_component_fraction = 0.02\n[compare.decimation]\nmax_error = 0.04\n"
      "[compare.registration.anneal]\nsteps = 2\n[frame.coarse.acceleration]\ncoarse_points = 900\n"
      "[compare.curvature]\nbeta = 2.4\n[compare.histogram]\nelevation_bins = 10\n[compare.sectors]\nreach_deg = 85.0\n"
      "[report.html.decimation]\ntarget_vertices = 30000\n";
  write_file(dir / "c.toml", config);
  const RunResult r =
      run_cranio("--config c.toml compare a.ply b.ply -o out --input-frame auto --accept-low-confidence", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ConfigDocument record = parse_config(read_file(dir / "out" / "config.toml"), "record");
  const ConfigDocument ran = to_document(resolve_settings("default", dir / "c.toml"), "ran");
  EXPECT_EQ(record.sections, ran.sections);
  const ConfigDocument preset = to_document(resolve_settings("default", std::nullopt), "preset");
  const ConfigDocument asked = parse_config(config, "asked");
  for (const auto& [section, values] : preset.sections)
    for (const auto& [key, value] : values) {
      ASSERT_TRUE(record.sections.count(section) && record.sections.at(section).count(key)) << section << "." << key;
      const bool changed = asked.sections.count(section) && asked.sections.at(section).count(key);
      EXPECT_EQ(record.sections.at(section).at(key), changed ? asked.sections.at(section).at(key) : value)
          << section << "." << key;
    }
}

}  // namespace
}  // namespace cranio::test
