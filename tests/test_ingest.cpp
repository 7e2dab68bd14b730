// Archive ingest on generated PACS-like archives: the series chosen against
// truth.json, DICOMDIR, the ledger, re-runs, 1 vs 2 workers, kill -9 and
// resume, and no identifiers in what is written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cranio/core/privacy.h>
#include <cranio/ingest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "archive_support.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

// A small image grid: 64 slices 2.5 mm apart (158 mm coverage: an infant
// head up to 36 months).
cranio::Run small_run() {
  return archive_test_run(64, 2.5);
}

nlohmann::json make_archive(const fs::path& dir, cranio::Run run) {
  run_phantom_archive(dir, run);
  return nlohmann::json::parse(read_file(dir / "truth.json"));
}

// The truth entry whose folder holds the plan study's files.
const nlohmann::json* truth_of(const PlannedStudy& p, const nlohmann::json& truth) {
  const std::string file = p.series.front().files.front();
  for (const nlohmann::json& t : truth["studies"])
    if (file.find("/" + t["folder"].get<std::string>() + "/") != std::string::npos) return &t;
  return nullptr;
}

std::string series_folder(const PlannedSeries& s) {
  return fs::path(s.files.front()).parent_path().filename().string();
}

TEST(Ingest, ChoosesTheSeriesAndBinsTheTruthNames) {
  ScratchDir dir;
  cranio::Run run = small_run();
  run.settings.archive.studies = 8;
  const nlohmann::json truth = make_archive(dir / "archive", run);
  IngestRequest rq{{(dir / "archive").string()}, (dir / "store").string(), true};
  const IngestPlan plan = plan_ingest(rq, run);
  ASSERT_EQ(plan.studies.size(), 8u);
  int checked = 0;
  for (const PlannedStudy& p : plan.studies) {
    const nlohmann::json* t = truth_of(p, truth);
    ASSERT_NE(t, nullptr);
    if ((*t)["expected"].is_null()) {
      EXPECT_EQ(p.chosen, -1);
      EXPECT_EQ(p.reason_code, "no_eligible_series");
    } else {
      ASSERT_GE(p.chosen, 0);
      EXPECT_EQ(series_folder(p.series[static_cast<std::size_t>(p.chosen)]), (*t)["expected"]);
      EXPECT_EQ(p.bin, (*t)["bin"]) << (*t)["folder"] << " age " << (*t)["age_months"];
      // The exact age, as kept: completed tenths of a month (privacy).
      EXPECT_NEAR(p.age_months, completed_tenth_months((*t)["age_months"].get<double>()), 1e-9);
    }
    for (const PlannedSeries& s : p.series) {
      const std::string expect = (*t)["series"][series_folder(s)];
      EXPECT_EQ(s.verdict.chosen ? "chosen" : s.verdict.reason_code, expect) << (*t)["folder"] << series_folder(s);
      ++checked;
    }
  }
  EXPECT_GE(checked, 28);
  EXPECT_EQ(plan.unreadable.size(), truth["unreadable_files"].size());
  EXPECT_EQ(plan.non_dicom_files, truth["non_dicom_files"].get<int>());
  EXPECT_FALSE(fs::exists(dir / "store")) << "a dry run writes nothing";
}

TEST(Ingest, ADicomdirGivesTheSamePlanAsItsFolder) {
  ScratchDir dir;
  cranio::Run run = small_run();
  run.settings.archive.studies = 4;
  run.settings.archive.dicomdir = true;
  const nlohmann::json truth = make_archive(dir / "archive", run);
  EXPECT_GT(truth["dicomdir_files"].get<int>(), 100);
  const IngestPlan by_folder = plan_ingest({{(dir / "archive").string()}, (dir / "s").string(), true}, run);
  const IngestPlan by_dir = plan_ingest({{(dir / "archive" / "DICOMDIR").string()}, (dir / "s").string(), true}, run);
  EXPECT_EQ(by_dir.dicomdirs, 1);
  ASSERT_EQ(by_dir.studies.size(), by_folder.studies.size());
  for (std::size_t i = 0; i < by_dir.studies.size(); ++i) {
    EXPECT_EQ(by_dir.studies[i].key, by_folder.studies[i].key);
    EXPECT_EQ(by_dir.studies[i].chosen, by_folder.studies[i].chosen);
    EXPECT_EQ(by_dir.studies[i].bin, by_folder.studies[i].bin);
  }
}

// Four studies in one bin (F, 3-6 months), none broken: three merges.
cranio::Run one_bin_run() {
  cranio::Run run = small_run();
  one_bin_archive(run.settings.archive, 4, 0);
  return run;
}

TEST(Ingest, OneAndTwoWorkersGiveIdenticalAtlasRevisions) {
  ScratchDir dir;
  cranio::Run run = one_bin_run();
  make_archive(dir / "archive", run);
  run.settings.ingest.workers = 1;
  const IngestRun one = run_ingest({{(dir / "archive").string()}, (dir / "one").string(), false}, run);
  run.settings.ingest.workers = 2;
  const IngestRun two = run_ingest({{(dir / "archive").string()}, (dir / "two").string(), false}, run);
  EXPECT_EQ(one.added, 4);
  EXPECT_EQ(two.added, 4);
  const auto a = store_revisions(dir / "one"), b = store_revisions(dir / "two");
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a.begin()->first, "F_3-6m");
  EXPECT_EQ(list_store((dir / "two").string()).front().members, 4);
  EXPECT_TRUE(a == b) << "the revision files differ between 1 and 2 workers";
}

// [ingest.working_grid] reaches the extraction: a 0.8 mm series ingested on
// a 1.6 mm grid stores a member surface of about a third of the faces
// (block means of 2 x 2 in-plane voxels; the 2.5 mm slices stay), and at 0
// the series' own grid is used.
TEST(Ingest, TheWorkingGridSetsTheGridTheMemberIsExtractedOn) {
  ScratchDir dir;
  cranio::Run run = small_run();
  run.settings.ct_phantom.columns = run.settings.ct_phantom.rows = 200;
  run.settings.ct_phantom.spacing_mm = {0.8, 0.8, 2.5};
  one_bin_archive(run.settings.archive, 1, 0);
  make_archive(dir / "archive", run);
  const auto member_faces = [&](double spacing_mm, const std::string& store) {
    run.settings.ingest_working_grid.spacing_mm = spacing_mm;
    const IngestRun r = run_ingest({{(dir / "archive").string()}, (dir / store).string(), false}, run);
    EXPECT_EQ(r.added, 1) << spacing_mm;
    std::vector<fs::path> surfaces;
    for (const auto& e : fs::directory_iterator(dir / store / "surfaces")) surfaces.push_back(e.path());
    EXPECT_EQ(surfaces.size(), 1u);
    return surfaces.empty() ? 0.0 : static_cast<double>(read_mesh(surfaces.front().string()).F.rows());
  };
  const double own = member_faces(0.0, "own"), coarse = member_faces(1.6, "coarse");
  std::printf("member faces: %.0f on the series' grid, %.0f on the 1.6 mm working grid\n", own, coarse);
  EXPECT_GT(coarse, 0.2 * own);
  EXPECT_LT(coarse, 0.5 * own);
}

// Studies whose faces the store cannot cut (here the brow is searched in
// only the top 5 % of the height) are recorded as failed with the reason,
// and nothing of them is stored; the run goes on to the next study.
TEST(Ingest, AFaceThatCannotBeCutIsRecordedFailedAndNotStored) {
  ScratchDir dir;
  cranio::Run run = small_run();
  one_bin_archive(run.settings.archive, 2, 0);
  run.settings.ct_phantom.face = true;
  run.settings.ct_phantom.face_vertices = 20000;
  make_archive(dir / "archive", run);
  run.settings.atlas.face_cut.max_glabella_depth_fraction = 0.05;
  const IngestRun r = run_ingest({{(dir / "archive").string()}, (dir / "store").string(), false}, run);
  EXPECT_EQ(r.studies, 2);
  EXPECT_EQ(r.added, 0);
  EXPECT_EQ(r.failed, 2);
  ASSERT_TRUE(r.failed_by_reason.contains("face_cut_failed"));
  EXPECT_EQ(r.failed_by_reason.at("face_cut_failed"), 2);
  EXPECT_TRUE(list_store((dir / "store").string()).empty());
  EXPECT_FALSE(fs::exists(dir / "store" / "surfaces") && !fs::is_empty(dir / "store" / "surfaces"));
}

TEST(Ingest, ARerunSkipsWhatIsDoneAndKeepsFailures) {
  ScratchDir dir;
  cranio::Run run = small_run();
  run.settings.archive.studies = 5;  // study 4: no eligible series; study 5: truncated
  make_archive(dir / "archive", run);
  const IngestRequest rq{{(dir / "archive").string()}, (dir / "store").string(), false};
  const IngestRun first = run_ingest(rq, run);
  EXPECT_EQ(first.studies, 5);
  EXPECT_EQ(first.added, 3);
  EXPECT_EQ(first.skipped, 1);
  EXPECT_EQ(first.failed, 1);
  EXPECT_EQ(first.skipped_by_reason.at("no_eligible_series"), 1);
  EXPECT_EQ(first.failed_by_reason.at("extraction_failed"), 1);
  const auto before = store_revisions(dir / "store");
  const IngestRun second = run_ingest(rq, run);
  EXPECT_EQ(second.added, 0);
  EXPECT_EQ(second.already_done, 3);
  EXPECT_EQ(second.failed, 1);
  EXPECT_TRUE(store_revisions(dir / "store") == before);
  const IngestStatus st = ingest_status((dir / "store").string());
  EXPECT_EQ(st.studies, 5);
  EXPECT_EQ(st.studies_by_state.at("added"), 3);
  EXPECT_EQ(st.studies_by_state.at("failed"), 1);
  EXPECT_EQ(st.studies_by_state.at("skipped"), 1);
  EXPECT_GT(st.stage_seconds.read + st.stage_seconds.surface, 0.0);
  // A re-exported archive (the same SOP instances under new file names and
  // folders) is known again by its content.
  fs::create_directories(dir / "copy");
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir / "archive"))
    if (e.is_regular_file())
      fs::copy_file(e.path(), dir / "copy" / ("X" + std::to_string(std::hash<std::string>{}(e.path().string()))));
  const IngestRun copy = run_ingest({{(dir / "copy").string()}, (dir / "store").string(), false}, run);
  EXPECT_EQ(copy.added, 0);
  EXPECT_EQ(copy.already_done, 3);
}

std::optional<int> run_and_kill(const std::vector<std::string>& args, std::chrono::milliseconds delay) {
  return run_cranio_killed_when(
      args, [] { return false; }, delay);
}

TEST(Ingest, KilledAtAnyMomentAndRerunItEndsWithTheSameAtlas) {
  ScratchDir dir;
  cranio::Run run = one_bin_run();
  make_archive(dir / "archive", run);
  const IngestRun ref = run_ingest({{(dir / "archive").string()}, (dir / "ref").string(), false}, run);
  ASSERT_EQ(ref.added, 4);
  const std::string config = (dir / "archive" / "config.toml").string();
  const std::vector<std::string> args{
      "--config", config, "ingest", (dir / "archive").string(), "--store", (dir / "killed").string(), "--workers", "2"};
  // The first delays fall in start-up and store creation, the later ones in
  // extraction and merging. A run that ends by itself must end well.
  int kills = 0;
  for (int ms : {20, 60, 150, 400, 900, 1500, 2200, 3000, 4000, 6000}) {
    const std::optional<int> code = run_and_kill(args, std::chrono::milliseconds(ms));
    if (code) {
      EXPECT_EQ(*code, 0) << "a rerun after a kill at " << ms << " ms failed";
      break;
    }
    ++kills;
  }
  EXPECT_GE(kills, 3) << "the runs were too quick to be interrupted";
  ASSERT_EQ(run_and_kill(args, std::chrono::minutes(5)), std::optional<int>(0));
  EXPECT_TRUE(store_revisions(dir / "killed") == store_revisions(dir / "ref"));
  EXPECT_EQ(list_store((dir / "killed").string()).front().members, 4);
  const CheckReport check = check_store((dir / "killed").string());
  EXPECT_TRUE(check.consistent) << (check.problems.empty() ? "" : check.problems.front());
  const IngestStatus st = ingest_status((dir / "killed").string());
  EXPECT_EQ(st.studies_by_state.at("added"), 4);
  EXPECT_EQ(st.studies_by_state.count("pending"), 0u);
}

TEST(Ingest, TheLedgerSummaryAndOutputHoldNoIdentifiers) {
  ScratchDir dir;
  cranio::Run run = small_run();
  run.settings.archive.studies = 5;
  make_archive(dir / "archive", run);
  const ArchiveIndex index = index_archive({(dir / "archive").string()});
  const std::string cfg = "--config '" + (dir / "archive" / "config.toml").string() + "' ";
  const RunResult r = run_cranio(cfg + "--json '" + (dir / "s.json").string() + "' ingest '" +
                                 (dir / "archive").string() + "' --store '" + (dir / "store").string() + "'");
  EXPECT_EQ(r.exit_code, 5) << "a failed study makes exit status 5: " << r.err;
  const RunResult dry = run_cranio(cfg + "ingest '" + (dir / "archive").string() + "' --store '" +
                                   (dir / "dry").string() + "' --dry-run");
  EXPECT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_NE(dry.out.find("take series 3 (CT, 64 slices, 2.5 mm, soft kernel)"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("not series 1 (CT, 1 slice, soft kernel): a localizer (scout)"), std::string::npos);
  EXPECT_NE(dry.out.find("a bone kernel; a soft-kernel series is taken"), std::string::npos);
  EXPECT_NE(dry.out.find("not series 4 (SR): a structured report (dose report)"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "dry")) << "a dry run writes nothing";
  const RunResult status = run_cranio("ingest status '" + (dir / "store").string() + "' --json");
  ASSERT_EQ(status.exit_code, 0) << status.err;
  const nlohmann::json j = nlohmann::json::parse(status.out);
  EXPECT_EQ(j["studies"], 5);
  EXPECT_EQ(j["bins"].size() + 0, nlohmann::json::parse(read_file(dir / "s.json"))["bins"].size());
  std::string written = read_file(dir / "store" / "catalog.sqlite") + read_file(dir / "s.json") + r.out + r.err +
                        status.out + dry.out + dry.err;
  if (fs::exists(dir / "store" / "catalog.sqlite-wal")) written += read_file(dir / "store" / "catalog.sqlite-wal");
  for (const std::string& needle : {std::string("PHANTOM^"), std::string("INFANT0"), std::string("CRANIO-0"),
                                    std::string("ACCCRANIO"), std::string("P0001"), dir.path().string()})
    EXPECT_EQ(written.find(needle), std::string::npos) << needle;
  for (const nlohmann::json& t : nlohmann::json::parse(read_file(dir / "archive" / "truth.json"))["studies"])
    EXPECT_EQ(written.find(t["birth_date"].get<std::string>()), std::string::npos);
  for (const ArchiveStudy& s : index.studies) {
    EXPECT_EQ(written.find(s.study_uid), std::string::npos);
    for (const ArchiveSeries& se : s.series) EXPECT_EQ(written.find(se.series.uid), std::string::npos);
  }
}

// At a terminal (util-linux `script` gives the command a pty): one progress
// line rewritten in place; elsewhere only the finished studies' lines.
TEST(Ingest, ProgressIsOneLineAtATerminalAndPlainLinesElsewhere) {
  if (std::system("command -v script > /dev/null") != 0) GTEST_SKIP() << "util-linux `script` is not installed";
  ScratchDir dir;
  cranio::Run run = small_run();
  run.settings.archive.studies = 3;
  make_archive(dir / "archive", run);
  const std::string cmd = std::string(CRANIO_BINARY) + " --config " + (dir / "archive" / "config.toml").string() +
                          " ingest " + (dir / "archive").string() + " --store ";
  const std::string typescript = (dir / "tty.log").string();
  ASSERT_EQ(std::system(("script -qec '" + cmd + (dir / "a").string() + "' " + typescript + " > /dev/null").c_str()),
            0);
  const std::string tty = read_file(typescript);
  EXPECT_NE(tty.find("\r\033[K1/3 studies, "), std::string::npos) << tty;
  EXPECT_NE(tty.find("/min, ETA "), std::string::npos);
  EXPECT_NE(tty.find("study 3 of 3 ("), std::string::npos);
  const RunResult plain = run_cranio("--config '" + (dir / "archive" / "config.toml").string() + "' ingest '" +
                                     (dir / "archive").string() + "' --store '" + (dir / "b").string() + "'");
  EXPECT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.err.find("\033[K"), std::string::npos);
  EXPECT_EQ(plain.out.find("/min"), std::string::npos);
  EXPECT_NE(plain.out.find("study 1 of 3 ("), std::string::npos);
}

}  // namespace
}  // namespace cranio::test
