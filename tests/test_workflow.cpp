// The Snakemake workflow (issue 19, docs/scale-out.md): on two local cores
// and through a real single-node Slurm cluster it must give the atlas
// revisions and the ledger `cranio ingest` gives on one machine.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cranio/ingest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "archive_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

bool on_path(const std::string& tool) {
  return std::system(("command -v " + tool + " > /dev/null 2>&1").c_str()) == 0;
}

// Runs a shell command in `cwd` with its output in `log`; returns the exit
// code and the seconds it took.
std::pair<int, double> shell(const std::string& command, const fs::path& cwd, const fs::path& log) {
  const std::string cmd = "cd '" + cwd.string() + "' && { " + command + "; } > '" + log.string() + "' 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s};
}

std::string tail(const fs::path& log) {
  const std::string text = read_file(log);
  return text.size() > 3000 ? text.substr(text.size() - 3000) : text;
}

// An archive over four age bins of both sexes, one study without an
// eligible series and one broken; and the atlas `cranio ingest` makes of it.
struct Reference {
  IngestRun run;
  std::map<std::string, std::string> revisions;
  IngestStatus status;
};

Reference archive_and_reference(const fs::path& dir) {
  cranio::Run run = archive_test_run(64, 2.5);
  ArchivePhantomOptions& a = run.settings.archive;
  a.studies = 6;
  a.min_age_months = 0.0;
  a.max_age_months = 12.0;
  run_phantom_archive(dir / "archive", run);
  Reference ref;
  ref.run = run_ingest({{(dir / "archive").string()}, (dir / "ref").string(), false}, run);
  ref.revisions = store_revisions(dir / "ref");
  ref.status = ingest_status((dir / "ref").string());
  return ref;
}

std::string snakemake(const std::string& store, const std::string& extra) {
  const std::string bin = fs::path(CRANIO_BINARY).parent_path().string();
  return "PATH='" + bin + "':\"$PATH\" snakemake -s '" + std::string(CRANIO_SOURCE_DIR) + "/workflows/Snakefile' " +
         extra + " --config archive=archive store=" + store + " cranio_config=archive/config.toml";
}

// What the workflow's store must share with the reference.
void expect_same_atlas(const fs::path& store, const Reference& ref) {
  EXPECT_TRUE(store_revisions(store) == ref.revisions) << "the atlas revisions differ from cranio ingest's";
  const IngestStatus st = ingest_status(store.string());
  EXPECT_EQ(st.studies_by_state, ref.status.studies_by_state);
  EXPECT_EQ(st.added_by_bin, ref.status.added_by_bin);
  EXPECT_EQ(st.series, ref.status.series) << "every series of every study has its ledger row";
  EXPECT_EQ(st.failed_by_reason, ref.status.failed_by_reason);
}

TEST(Workflow, SnakemakeOnTwoCoresGivesTheAtlasOfIngest) {
  if (!on_path("snakemake")) GTEST_SKIP() << "SKIPPED: snakemake is not installed (bash scripts/bootstrap installs it)";
  ScratchDir dir;
  const Reference ref = archive_and_reference(dir.path());
  ASSERT_EQ(ref.run.added, 4);
  int shared_bins = 0;
  for (const auto& [bin, n] : ref.run.added_by_bin) shared_bins += n > 1 ? 1 : 0;
  ASSERT_GE(shared_bins, 1) << "a bin with two members makes the merge order matter";
  const auto [code, seconds] = shell(snakemake("store", "--cores 2"), dir.path(), dir / "run.log");
  ASSERT_EQ(code, 0) << tail(dir / "run.log");
  std::printf("snakemake --cores 2: %.1f s for 6 studies (cranio ingest: %.1f s)\n", seconds, ref.run.seconds);
  expect_same_atlas(dir / "store", ref);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "store.work" / "ingest.json"))["already_done"], 4);
  // Run again: nothing to do, nothing changed.
  const auto again = shell(snakemake("store", "--cores 2"), dir.path(), dir / "again.log");
  EXPECT_EQ(again.first, 0) << tail(dir / "again.log");
  EXPECT_NE(read_file(dir / "again.log").find("Nothing to be done"), std::string::npos) << tail(dir / "again.log");
  expect_same_atlas(dir / "store", ref);
}

// The steps take files other tools may have written: a bad plan or
// extraction record is exit 3 with one line, and the store is left as it was.
TEST(Workflow, StepsRefuseABadPlanOrExtractionWithOneLine) {
  ScratchDir dir;
  ASSERT_EQ(run_cranio("atlas init '" + (dir / "store").string() + "'").exit_code, 0);
  const std::string before = read_file(dir / "store" / "catalog.sqlite");
  const std::string good_plan = R"({"plan": {"studies": [{"series": [{"files": ["/nonexistent/1.dcm"]}]}]}})";
  const std::vector<std::pair<std::string, std::string>> plans{
      {"{", "not valid JSON"},
      {"[]", "no plan.studies"},
      {R"({"plan": {"studies": [{"series": 5}]}})", "not the JSON of an ingest dry run"},
      {R"({"plan": {"studies": [{"series": [{"files": [1]}]}]}})", "type must be string"},
      {R"({"plan": {"studies": [{"series": [{"slices": 3}]}]}})", "--show-paths"},
      {good_plan, "/nonexistent/1.dcm"}};
  for (const auto& [text, expected] : plans) {
    write_file(dir / "plan.json", text);
    const RunResult r = run_cranio("ingest extract '" + (dir / "plan.json").string() + "' --study 1 -o '" +
                                   (dir / "s.ply").string() + "'");
    EXPECT_EQ(r.exit_code, 3) << text << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << text << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const RunResult no_study = run_cranio("ingest extract '" + (dir / "plan.json").string() + "' --study 7 -o x.ply");
  EXPECT_EQ(no_study.exit_code, 3);
  EXPECT_NE(no_study.err.find("the plan has no study 7"), std::string::npos) << no_study.err;
  write_file(dir / "s.ply.json", R"({"content_hash": 5})");
  const RunResult merge = run_cranio("ingest merge '" + (dir / "plan.json").string() + "' --study 1 --surface '" +
                                     (dir / "s.ply").string() + "' --store '" + (dir / "store").string() + "'");
  EXPECT_EQ(merge.exit_code, 3) << merge.err;
  EXPECT_NE(merge.err.find("not what ingest extract writes"), std::string::npos) << merge.err;
  EXPECT_TRUE(read_file(dir / "store" / "catalog.sqlite") == before) << "a refused merge changes nothing";
  EXPECT_TRUE(read_ledger((dir / "store").string()).empty());
  EXPECT_TRUE(list_store((dir / "store").string()).empty());
}

// Stops the daemons a test started, whatever happens in it.
struct SlurmCluster {
  fs::path dir;
  ~SlurmCluster() {
    const std::string stop = "bash '" + std::string(CRANIO_SOURCE_DIR) + "/scripts/slurm-localhost' stop '" +
                             dir.string() + "' > /dev/null 2>&1";
    if (std::system(stop.c_str()) != 0) std::fprintf(stderr, "slurm-localhost stop failed\n");
  }
};

TEST(Workflow, SlurmProfileOnARealClusterGivesTheAtlasOfIngest) {
  if (!on_path("slurmctld") || !on_path("slurmd") || !on_path("snakemake"))
    GTEST_SKIP() << "SKIPPED: slurm-wlm or snakemake is not installed (bash scripts/bootstrap installs them)";
  if (geteuid() != 0) GTEST_SKIP() << "SKIPPED: the local Slurm cluster needs root (slurmd starts the jobs)";
  ScratchDir dir;
  const Reference ref = archive_and_reference(dir.path());
  SlurmCluster cluster{dir / "slurm"};
  const auto up = shell(
      "bash '" + std::string(CRANIO_SOURCE_DIR) + "/scripts/slurm-localhost' start '" + cluster.dir.string() + "'",
      dir.path(), dir / "slurm-start.log");
  ASSERT_EQ(up.first, 0) << tail(dir / "slurm-start.log");
  const std::string env = "export SLURM_CONF='" + (cluster.dir / "slurm.conf").string() + "' USER=root; ";
  const auto [code, seconds] =
      shell(env + snakemake("store", "--profile '" + std::string(CRANIO_SOURCE_DIR) + "/workflows/profiles/slurm'"),
            dir.path(), dir / "run.log");
  ASSERT_EQ(code, 0) << tail(dir / "run.log");
  std::printf("snakemake on Slurm: %.1f s for 6 studies (cranio ingest: %.1f s)\n", seconds, ref.run.seconds);
  // The extractions really went through Slurm: one sbatch log per job.
  int slurm_jobs = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / ".snakemake" / "slurm_logs" / "rule_extract"))
    slurm_jobs += e.path().extension() == ".log" ? 1 : 0;
  EXPECT_EQ(slurm_jobs, ref.run.added + ref.run.failed) << "one Slurm job per chosen series";
  EXPECT_NE(read_file(dir / "run.log").find("submitted with SLURM jobid"), std::string::npos);
  expect_same_atlas(dir / "store", ref);
}

}  // namespace
}  // namespace cranio::test
