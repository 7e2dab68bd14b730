// An atlas bin's members' indices and scores: kept by the store when a
// member is added, filled in for a store that lacks them, and a patient's
// placed among them in the findings (docs/indices.md, "Among the atlas bin").
// Truth: generated heads whose width grows member by member, so that their
// cephalic indices ascend, and a patient wider than all of them.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cranio/io.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>
#include <nlohmann/json.hpp>

#include <cmath>

#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

constexpr int kMembers = 5;

Run quiet_run() {
  Run run;
  run.settings = resolve_settings("default", std::nullopt);
  run.settings.report.render.enabled = false;  // the numbers are checked here, not the pictures
  return run;
}

fs::path write_head(const fs::path& file, double width_mm, int seed) {
  HeadOptions o;
  o.vertices = 8000;
  o.seed = seed;
  o.width_mm = width_mm;
  write_mesh(infant_head(o).mesh, file);
  return file;
}

// A store of kMembers heads, 108 to 116 mm wide, boys of 5 months.
std::string make_store(const ScratchDir& dir, const Run& run) {
  const std::string store = (dir / "store").string();
  (void)run_atlas_init(store, false, run);
  for (int i = 0; i < kMembers; ++i) {
    AtlasAddRequest rq;
    rq.store = store;
    rq.input = write_head(dir / ("m" + std::to_string(i) + ".ply"), 108.0 + 2.0 * i, 20 + i).string();
    rq.age_months = 5.0;
    rq.sex = "M";
    const AtlasAddRun r = run_atlas_add(rq, run);
    EXPECT_EQ(r.members_measured, 1) << "member " << i;
  }
  return store;
}

void drop_member_measures(const std::string& store) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((fs::path(store) / "catalog.sqlite").string().c_str(), &db), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, "DROP TABLE member_measures", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
}

TEST(AtlasStore, MembersIndicesAreKeptAndAPatientIsPlacedAmongThem) {
  ScratchDir dir;
  const cranio::Run run = quiet_run();
  const std::string store = make_store(dir, run);
  const std::string bin = "M_3-6m";
  // Kept: each member's values are those of its stored surface, measured
  // again here; the cephalic index ascends with the width.
  const std::vector<MemberMeasures> kept = read_member_measures(store, bin, member_measure_method(run.settings));
  ASSERT_EQ(kept.size(), static_cast<std::size_t>(kMembers));
  std::vector<double> ci;
  for (const auto& [position, surface] : read_bin_surfaces(store, bin)) {
    Mesh lps = surface;
    lps.frame = Frame::Lps;
    const std::map<std::string, double> truth = head_measure_values(measure_head(lps, run.settings.compare));
    const MemberMeasures& m = kept[static_cast<std::size_t>(position - 1)];
    ASSERT_EQ(m.position, position);
    for (const char* name : {"cephalic_index", "cvai_percent", "head_circumference_cm", "PAS", "AS"}) {
      ASSERT_TRUE(m.values.contains(name)) << name;
      EXPECT_NEAR(m.values.at(name), truth.at(name), 1e-9) << name << " member " << position;
    }
    ci.push_back(m.values.at("cephalic_index"));
  }
  for (std::size_t i = 1; i < ci.size(); ++i) EXPECT_GT(ci[i], ci[i - 1]) << "member " << i + 1;

  // A patient wider than every member: above all of them, z by the members' mean and SD.
  CompareRequest rq;
  rq.a = write_head(dir / "patient.ply", 124.0, 40).string();
  rq.atlas_store = store;
  rq.age_months = 5.0;
  rq.sex = "M";
  rq.out_dir = dir / "out";
  const CompareRun r = run_compare(rq, run);
  EXPECT_EQ(r.atlas->member_measures.measured_now, 0);  // all kept already
  double mean = 0.0, ss = 0.0;
  for (double x : ci) mean += x / kMembers;
  for (double x : ci) ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / (kMembers - 1));
  const nlohmann::json metrics = nlohmann::json::parse(read_file(dir / "out" / "metrics.json"));
  const nlohmann::json& placed = metrics["atlas"]["member_ranges"]["cephalic_index"];
  std::printf("patient CI %.2f among members %.2f +/- %.2f: z %.2f, percentile %.0f\n", placed["value"].get<double>(),
              mean, sd, placed["z"].get<double>(), placed["percentile"].get<double>());
  EXPECT_EQ(placed["members"], kMembers);
  EXPECT_EQ(placed["below"], kMembers);
  EXPECT_DOUBLE_EQ(placed["percentile"].get<double>(), 100.0);
  EXPECT_NEAR(placed["mean"].get<double>(), mean, 1e-9);
  EXPECT_NEAR(placed["sd"].get<double>(), sd, 1e-9);
  EXPECT_NEAR(placed["z"].get<double>(), (placed["value"].get<double>() - mean) / sd, 1e-9);
  EXPECT_GT(placed["z"].get<double>(), 1.0);
  // The findings say it, and PAS (no published range) takes the bin's.
  bool ci_line = false, pas_line = false;
  for (const nlohmann::json& f : metrics["findings"]) {
    const std::string sentence = f["sentence"];
    if (f["measure"] == "cephalic index") {
      ci_line = true;
      EXPECT_NE(sentence.find("Among the 5 members of the atlas bin M_3-6m"), std::string::npos) << sentence;
      EXPECT_NE(sentence.find("above 5 of them"), std::string::npos) << sentence;
      EXPECT_EQ(f["atlas_bin"]["below"], kMembers);
    }
    if (f["measure"] == "Posterior asymmetry PAS") {
      pas_line = true;
      EXPECT_NE(f["normal_range"].get<std::string>().find("atlas bin M_3-6m"), std::string::npos) << f.dump();
      EXPECT_TRUE(f["z"].is_number()) << f.dump();
    }
  }
  EXPECT_TRUE(ci_line && pas_line) << metrics["findings"].dump();
  const std::string html = read_file(dir / "out" / "report.html");
  EXPECT_NE(html.find("Among the 5 members of the atlas bin M_3-6m"), std::string::npos);
}

TEST(AtlasStore, AStoreWithoutMembersIndicesIsFilledOnFirstUseAndByRebuild) {
  ScratchDir dir;
  const cranio::Run run = quiet_run();
  const std::string store = make_store(dir, run);
  const std::string bin = "M_3-6m";
  const std::string method = member_measure_method(run.settings);
  const std::vector<MemberMeasures> before = read_member_measures(store, bin, method);
  // A store made before members were measured has no such table.
  drop_member_measures(store);
  EXPECT_TRUE(read_member_measures(store, bin, method).empty());
  const BinMemberMeasures first = bin_member_measures(store, bin, run);
  EXPECT_EQ(first.measured_now, kMembers);
  EXPECT_TRUE(first.recorded) << first.not_recorded;
  EXPECT_EQ(bin_member_measures(store, bin, run).measured_now, 0);  // kept now
  const std::vector<MemberMeasures> after = read_member_measures(store, bin, method);
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    ASSERT_EQ(after[i].values.size(), before[i].values.size()) << "member " << i + 1;
    for (const auto& [name, value] : before[i].values)
      EXPECT_NEAR(after[i].values.at(name), value, 1e-9) << name << " member " << i + 1;
  }
  // Other measuring settings: every member is measured again by them.
  cranio::Run other = run;
  other.settings.compare.indices.plane_step_mm = 0.5;
  EXPECT_NE(member_measure_method(other.settings), method);
  EXPECT_EQ(bin_member_measures(store, bin, other).measured_now, kMembers);
  // `atlas rebuild` measures every member again.
  drop_member_measures(store);
  const AtlasRebuildRun rebuilt = run_atlas_rebuild(store, bin, run);
  EXPECT_EQ(rebuilt.members_measured, kMembers);
  EXPECT_EQ(read_member_measures(store, bin, method).size(), static_cast<std::size_t>(kMembers));
}

}  // namespace
}  // namespace cranio::test
