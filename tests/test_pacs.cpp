// PACS ingest against a real Orthanc on loopback: C-FIND with ages, C-GET
// and C-MOVE retrieval of the chosen series only, the same atlas as the
// folder ingest, re-runs, a PACS that refuses or goes away, and an
// unreachable one. Skips visibly when Orthanc is not installed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cranio/ingest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "archive_support.h"
#include "orthanc_server.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

// Four studies of one bin (F, 3-6 months), the fourth with no eligible
// series; thick slices keep Orthanc's load short (36 slices of 4.4 mm).
cranio::Run pacs_run() {
  cranio::Run run = archive_test_run(36, 4.4);
  run.settings.selection.max_slice_spacing_mm = 5.0;
  one_bin_archive(run.settings.archive, 4, 4);
  run.settings.pacs.retries = 1;
  run.settings.pacs.retry_backoff_s = 0.2;
  run.settings.pacs.timeout_s = 10;
  return run;
}

std::vector<fs::path> study_folders(const fs::path& archive) {
  std::vector<fs::path> out;
  for (const fs::directory_entry& e : fs::directory_iterator(archive))
    if (e.is_directory()) out.push_back(e.path());
  return out;
}

PacsIngestRequest request(const OrthancServer& pacs, const fs::path& store) {
  PacsIngestRequest rq;
  rq.pacs.node = {"127.0.0.1", pacs.port(), "ORTHANC"};
  rq.store = store.string();
  return rq;
}

TEST(Pacs, FindGetAndMoveIngestTheChosenSeriesIntoTheSameAtlasAsTheFolder) {
  if (!OrthancServer::installed()) GTEST_SKIP() << "Orthanc is not installed: bash scripts/bootstrap installs it";
  ScratchDir dir;
  cranio::Run run = pacs_run();
  run_phantom_archive(dir / "archive", run);
  const IngestRun folder = run_ingest({{(dir / "archive").string()}, (dir / "folder").string(), false}, run);
  ASSERT_EQ(folder.added, 3);
  const int move_port = free_port();
  OrthancServer pacs(dir / "orthanc", move_port);
  pacs.start();
  pacs.load(study_folders(dir / "archive"));

  PacsRequest find{{"127.0.0.1", pacs.port(), "ORTHANC"}, {}};
  const PacsFindRun all = run_pacs_find(find, run);
  ASSERT_EQ(all.studies.size(), 4u);
  for (const PacsStudy& s : all.studies) {
    EXPECT_EQ(s.demographics.sex, "F");
    EXPECT_GE(s.demographics.age_months, 3.0);  // from PatientAge or from the birth date
    EXPECT_LT(s.demographics.age_months, 6.0);
    EXPECT_TRUE(s.series.size() == 4 || s.series.size() == 2) << s.series.size();
  }
  find.query.age_from_months = 0.0;
  find.query.age_to_months = 2.0;
  EXPECT_TRUE(run_pacs_find(find, run).studies.empty()) << "the age filter";

  const PacsIngestRun got = run_pacs_ingest(request(pacs, dir / "get"), run);
  EXPECT_EQ(got.ingest.added, 3);
  EXPECT_EQ(got.ingest.skipped, 1);
  EXPECT_EQ(got.retrieved_series, 3) << "only the chosen series are retrieved whole";
  EXPECT_EQ(got.sampled_series, 6) << "the bone and soft series of each eligible study, one instance each";
  EXPECT_TRUE(store_revisions(dir / "get") == store_revisions(dir / "folder"));
  EXPECT_FALSE(fs::exists(dir / "get" / "spool")) << "the spool is emptied";

  const PacsIngestRun again = run_pacs_ingest(request(pacs, dir / "get"), run);
  EXPECT_EQ(again.ingest.already_done, 3);
  EXPECT_EQ(again.retrieved_series, 0);

  PacsIngestRequest mv = request(pacs, dir / "move");
  mv.method = RetrieveMethod::Move;
  mv.move_port = move_port;
  const PacsIngestRun moved = run_pacs_ingest(mv, run);
  EXPECT_EQ(moved.ingest.added, 3);
  EXPECT_TRUE(store_revisions(dir / "move") == store_revisions(dir / "folder"));
}

TEST(Pacs, ARefusingVanishingOrUnreachablePacsGivesReasonsAndResumes) {
  if (!OrthancServer::installed()) GTEST_SKIP() << "Orthanc is not installed: bash scripts/bootstrap installs it";
  ScratchDir dir;
  cranio::Run run = pacs_run();
  run_phantom_archive(dir / "archive", run);
  const IngestRun folder = run_ingest({{(dir / "archive").string()}, (dir / "folder").string(), false}, run);
  const int move_port = free_port();
  OrthancServer pacs(dir / "orthanc", move_port);
  pacs.start();
  pacs.load(study_folders(dir / "archive"));

  // C-MOVE to an AE title Orthanc does not know: refused, one failed row per study.
  PacsIngestRequest refused = request(pacs, dir / "refused");
  refused.method = RetrieveMethod::Move;
  refused.move_port = move_port;
  refused.move_ae = "STRANGER";
  const PacsIngestRun r = run_pacs_ingest(refused, run);
  EXPECT_EQ(r.ingest.failed, 3);
  EXPECT_EQ(r.ingest.failed_by_reason.at("retrieve_failed"), 3);
  const IngestStatus st = ingest_status((dir / "refused").string());
  EXPECT_EQ(st.failed_by_reason.at("retrieve_failed"), 3);

  // The PACS goes away while the CLI retrieves: failed rows, exit 5; back
  // again, --retry-failed completes the atlas as the folder ingest made it.
  const std::string cfg = (dir / "archive" / "config.toml").string();
  const std::string args = "--config '" + cfg + "' pacs ingest --host 127.0.0.1 --port " + std::to_string(pacs.port()) +
                           " --called-ae ORTHANC --store '" + (dir / "vanish").string() + "'";
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    pacs.stop();
  });
  const RunResult gone = run_cranio(args);
  killer.join();
  ASSERT_EQ(gone.exit_code, 5) << "the PACS went away during the retrievals: " << gone.err << gone.out;
  EXPECT_GE(ingest_status((dir / "vanish").string()).failed_by_reason.at("retrieve_failed"), 1);
  pacs.start();
  const RunResult back = run_cranio(args + " --retry-failed");
  EXPECT_EQ(back.exit_code, 0) << back.err << back.out;
  EXPECT_TRUE(store_revisions(dir / "vanish") == store_revisions(dir / "folder"));

  pacs.stop();
  PacsRequest find{{"127.0.0.1", pacs.port(), "ORTHANC"}, {}};
  try {
    run_pacs_find(find, run);
    ADD_FAILURE() << "no error from a closed port";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("after 2 attempts"), std::string::npos) << e.what();
  }
  const RunResult unreachable =
      run_cranio("pacs find --host 127.0.0.1 --port " + std::to_string(pacs.port()) + " --called-ae ORTHANC");
  EXPECT_EQ(unreachable.exit_code, 3);
  EXPECT_EQ(std::count(unreachable.err.begin(), unreachable.err.end(), '\n'), 1) << unreachable.err;
}

}  // namespace
}  // namespace cranio::test
