// PACS ingest against a real Orthanc on loopback: C-FIND with ages, C-GET
// and C-MOVE retrieval of the chosen series only, the same atlas as the
// folder ingest, re-runs, a PACS that refuses or goes away, and an
// unreachable one; the results of a comparison stored into the CT's study
// and read back. Skips visibly when Orthanc is not installed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cranio/ingest.h>
#include <cranio/pipeline.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "archive_support.h"
#include "orthanc_server.h"
#include "test_support.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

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

// The folders under a store's spool and their modes.
std::map<std::string, fs::perms> spool_modes(const fs::path& store) {
  std::map<std::string, fs::perms> out;
  std::error_code ec;
  const fs::path spool = store / "spool";
  if (!fs::exists(spool, ec)) return out;
  out["spool"] = fs::status(spool, ec).permissions();
  for (const fs::directory_entry& e : fs::directory_iterator(spool, ec))
    if (e.is_directory(ec)) out[e.path().filename().string()] = e.status(ec).permissions();
  return out;
}

bool spool_holds_instances(const fs::path& store) {
  std::error_code ec;
  if (!fs::exists(store / "spool", ec)) return false;
  for (fs::recursive_directory_iterator it(store / "spool", ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec) && it->path().filename() != ".lock") return true;
  return false;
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

  // The spool has the store's access while the studies are merged.
  std::map<std::string, fs::perms> seen;
  const PacsIngestRun got = run_pacs_ingest(request(pacs, dir / "get"), run, [&](const IngestProgress&) {
    for (const auto& [name, mode] : spool_modes(dir / "get")) seen[name] = mode;
  });
  ASSERT_EQ(seen.size(), 2u) << "the spool and this run's folder";
  for (const auto& [name, mode] : seen) EXPECT_EQ(mode, fs::perms::owner_all) << name;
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
  EXPECT_FALSE(fs::exists(dir / "refused" / "spool")) << "failed retrievals leave no spool";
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
  EXPECT_FALSE(fs::exists(dir / "vanish" / "spool")) << "a failed retrieval leaves no spool";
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

// A kill -9 leaves a run's spool; the next run removes it. (Its access
// while a run lives, and that it is gone after a run that ended well or
// whose retrievals failed: the two tests above.)
TEST(Pacs, AKilledRunsSpoolIsRemovedByTheNextRun) {
  if (!OrthancServer::installed()) GTEST_SKIP() << "Orthanc is not installed: bash scripts/bootstrap installs it";
  ScratchDir dir;
  cranio::Run run = pacs_run();
  run_phantom_archive(dir / "archive", run);
  const int move_port = free_port();
  OrthancServer pacs(dir / "orthanc", move_port);
  pacs.start();
  pacs.load(study_folders(dir / "archive"));

  const std::vector<std::string> args{"--config",    (dir / "archive" / "config.toml").string(),
                                      "pacs",        "ingest",
                                      "--host",      "127.0.0.1",
                                      "--port",      std::to_string(pacs.port()),
                                      "--called-ae", "ORTHANC",
                                      "--store",     (dir / "killed").string()};
  const std::optional<int> killed = run_cranio_killed_when(
      args, [&] { return spool_holds_instances(dir / "killed"); }, std::chrono::minutes(3));
  ASSERT_FALSE(killed.has_value()) << "the run ended (exit " << killed.value_or(-1)
                                   << ") before its spool held a study";
  EXPECT_TRUE(spool_holds_instances(dir / "killed")) << "a kill -9 leaves its spool";
  const RunResult next = run_cranio("--config '" + args[1] + "' pacs ingest --host 127.0.0.1 --port " + args[7] +
                                    " --called-ae ORTHANC --store '" + args[11] + "'");
  EXPECT_EQ(next.exit_code, 0) << next.err << next.out;
  EXPECT_FALSE(fs::exists(dir / "killed" / "spool")) << "the next run removes a killed run's spool";
  EXPECT_EQ(ingest_status((dir / "killed").string()).studies_by_state.at("added"), 3);
}

}  // namespace
}  // namespace cranio::test

namespace cranio::test {
namespace {

// stdout and stderr of a shell command.
std::string command_output(const std::string& command) {
  std::string out;
  if (FILE* p = popen((command + " 2>&1").c_str(), "r")) {
    char buf[4096];
    for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, got);
    pclose(p);
  }
  return out;
}

std::string dataset_string(DcmItem& ds, const DcmTagKey& tag) {
  OFString v;
  ds.findAndGetOFString(tag, v);
  return v.c_str();
}

// The SR's NUMs that a container CONTAINS (the findings; not their
// properties): concept meaning -> value, read item by item with dcmdata.
// (DSRDocument::read refuses the SOP Class UID as a VR violation in this
// test's process, after the comparison and retrievals, although the same
// file reads cleanly in a process of its own and in DicomResults.*.)
void sr_numbers(DcmItem& item, std::map<std::string, double>& out) {
  DcmSequenceOfItems* content = nullptr;
  if (item.findAndGetSequence(DCM_ContentSequence, content).bad() || content == nullptr) return;
  for (unsigned long i = 0; i < content->card(); ++i) {
    DcmItem& child = *content->getItem(i);
    if (dataset_string(child, DCM_ValueType) == "NUM" && dataset_string(child, DCM_RelationshipType) == "CONTAINS") {
      DcmItem* name = nullptr;
      DcmItem* measured = nullptr;
      child.findAndGetSequenceItem(DCM_ConceptNameCodeSequence, name);
      const bool has_value = child.findAndGetSequenceItem(DCM_MeasuredValueSequence, measured).good() &&
                             measured != nullptr && !dataset_string(*measured, DCM_NumericValue).empty();
      out[name ? dataset_string(*name, DCM_CodeMeaning) : ""] =
          has_value ? std::atof(dataset_string(*measured, DCM_NumericValue).c_str()) : std::nan("");
    }
    sr_numbers(child, out);
  }
}

std::map<std::string, double> sr_numbers(const fs::path& file) {
  DcmFileFormat ff;
  EXPECT_TRUE(ff.loadFile(OFFilename(file.c_str())).good());
  EXPECT_EQ(dataset_string(*ff.getDataset(), DCM_SOPClassUID), UID_ComprehensiveSRStorage);
  std::map<std::string, double> out;
  sr_numbers(*ff.getDataset(), out);
  return out;
}

// Whether a socket listens on the TCP port (/proc/net/tcp, tcp6: state 0A).
bool listening_on(int port) {
  char hex[8];
  std::snprintf(hex, sizeof hex, ":%04X", port);
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state;
      fields >> slot >> local >> remote >> state;
      if (state == "0A" && local.size() > 5 && local.substr(local.size() - 5) == hex) return true;
    }
  }
  return false;
}

// Another DICOM node pushes a foreign series to cranio's C-MOVE port while
// a real Orthanc C-MOVE runs: once under the PACS's own AE title (its
// instances are refused, 0124), once under another (the association is
// refused). The atlas is the folder ingest's, and the summary counts both.
TEST(Pacs, TheMoveReceiverTakesOnlyTheSeriesItAskedFor) {
  if (!OrthancServer::installed()) GTEST_SKIP() << "Orthanc is not installed: bash scripts/bootstrap installs it";
  ScratchDir dir;
  cranio::Run run = pacs_run();
  run_phantom_archive(dir / "archive", run);
  const IngestRun folder = run_ingest({{(dir / "archive").string()}, (dir / "folder").string(), false}, run);
  ASSERT_EQ(folder.added, 3);
  small_ct(dir / "foreign", 77);
  std::string foreign;  // three of its instances are enough to be refused
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "foreign"))
    if (e.is_regular_file() && std::count(foreign.begin(), foreign.end(), '\'') < 6)
      foreign += " '" + e.path().string() + "'";
  const int move_port = free_port();
  OrthancServer pacs(dir / "orthanc", move_port);
  pacs.start();
  pacs.load(study_folders(dir / "archive"));

  std::atomic<bool> done{false};
  std::thread pusher([&] {
    for (int i = 0; !done.load(); ++i) {
      // Only at a listening port: a client's connect to a free port on
      // loopback may pick that very port as its own and hold it.
      if (!listening_on(move_port)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      const std::string ae = i % 2 == 0 ? "ORTHANC" : "STRANGER";
      command_output("storescu -nh -aet " + ae + " -aec CRANIO 127.0.0.1 " + std::to_string(move_port) + foreign);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  // The ingest in a process of its own: the pushes' storescu processes,
  // children of this one, must not inherit the receiver's listening socket.
  const RunResult moved =
      run_cranio("--json '" + (dir / "move.json").string() + "' --config '" +
                 (dir / "archive" / "config.toml").string() + "' pacs ingest --host 127.0.0.1 --port " +
                 std::to_string(pacs.port()) + " --called-ae ORTHANC --retrieve move --move-port " +
                 std::to_string(move_port) + " --store '" + (dir / "move").string() + "'");
  done = true;
  pusher.join();
  ASSERT_EQ(moved.exit_code, 0) << moved.err << moved.out;
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir / "move.json"));
  EXPECT_EQ(summary.at("added").get<int>(), 3) << summary.dump();
  EXPECT_GT(summary.at("refused_instances").get<int>(), 0) << "the foreign series under the PACS's AE title";
  EXPECT_GT(summary.at("refused_associations").get<int>(), 0) << "the foreign node under its own AE title";
  EXPECT_NE(moved.out.find("refused " + std::to_string(summary.at("refused_instances").get<int>()) + " instances"),
            std::string::npos)
      << moved.out;
  EXPECT_TRUE(store_revisions(dir / "move") == store_revisions(dir / "folder"));
}

TEST(Pacs, TheResultsJoinTheCtsStudyAndComeBackUnchanged) {
  if (!OrthancServer::installed()) GTEST_SKIP() << "Orthanc is not installed: bash scripts/bootstrap installs it";
  ScratchDir dir;
  const fs::path a = small_ct(dir / "ct_a", 3), b = small_ct(dir / "ct_b", 4);
  const int commit_port = free_port();
  OrthancServer pacs(dir / "orthanc", commit_port);
  pacs.start();
  pacs.load({a});
  const PacsNode node{"127.0.0.1", pacs.port(), "ORTHANC"};

  cranio::Run run = pacs_run();
  CompareRequest rq;
  rq.a = a.string();
  rq.b = b.string();
  rq.out_dir = dir / "out";
  rq.dicom.out_dir = dir / "dicom";
  rq.dicom.pacs = node;
  rq.dicom.store = true;
  rq.dicom.commit_port = commit_port;
  const CompareRun r = run_compare(rq, run);
  ASSERT_TRUE(r.dicom && r.dicom->stored);
  const PacsStoreResult& stored = *r.dicom->stored;
  EXPECT_EQ(r.dicom->study_source, "CT header");
  EXPECT_EQ(stored.sent, 2);
  EXPECT_EQ(stored.verified, 2);
  EXPECT_EQ(stored.commitment, "committed");
  EXPECT_EQ(stored.committed, 2);

  // The study of the CT now holds the CT, the PDF's and the SR's series.
  const PatientStudy ct = read_patient_study(discover_series(a.string()).series.front().files.front());
  PacsQuery any;
  any.modality = "";
  const std::vector<PacsStudy> studies = pacs_find(node, any, run.settings.pacs);
  ASSERT_EQ(studies.size(), 1u) << "nothing went into a study of its own";
  EXPECT_EQ(studies[0].study_uid, ct.study_uid);
  std::map<std::string, std::string> series_of;  // modality -> series UID
  for (const PacsSeries& s : studies[0].series) series_of[s.modality] = s.series_uid;
  ASSERT_EQ(series_of.size(), 3u);
  ASSERT_TRUE(series_of.count("DOC") && series_of.count("SR"));

  // Retrieved by C-GET: the PDF byte for byte, the SR with metrics.json's numbers.
  for (const char* m : {"DOC", "SR"}) {
    RetrieveRequest get;
    get.study_uid = ct.study_uid;
    get.series_uid = series_of[m];
    get.folder = (dir / "back" / m).string();
    pacs_retrieve(node, get, run.settings.pacs);
  }
  DcmFileFormat pdf;
  ASSERT_TRUE(pdf.loadFile(OFFilename((dir / "back" / "DOC" / "I0000001").c_str())).good());
  const Uint8* bytes = nullptr;
  unsigned long n = 0;
  Uint32 length = 0;
  DcmDataset& pds = *pdf.getDataset();
  ASSERT_TRUE(pds.findAndGetUint8Array(DCM_EncapsulatedDocument, bytes, &n).good());
  ASSERT_TRUE(pds.findAndGetUint32(DCM_EncapsulatedDocumentLength, length).good());
  EXPECT_TRUE(std::string(reinterpret_cast<const char*>(bytes), length) == read_file(rq.out_dir / "report.pdf"))
      << "the retrieved PDF differs from report.pdf";
  EXPECT_EQ(dataset_string(pds, DCM_PatientID), ct.patient_id);
  EXPECT_EQ(dataset_string(pds, DCM_PatientName), ct.patient_name);
  EXPECT_EQ(dataset_string(pds, DCM_AccessionNumber), ct.accession_number);

  const nlohmann::json metrics = nlohmann::json::parse(read_file(rq.out_dir / "metrics.json"));
  const std::map<std::string, double> numbers = sr_numbers(dir / "back" / "SR" / "I0000001");
  int compared = 0;
  for (const nlohmann::json& f : metrics["findings"]) {
    const std::string meaning = finding_code(f["measure"]).meaning;
    ASSERT_EQ(numbers.count(meaning), 1u) << meaning;
    if (f["value"].is_null()) {
      EXPECT_TRUE(std::isnan(numbers.at(meaning))) << meaning;
      continue;
    }
    const double v = f["value"];
    EXPECT_NEAR(numbers.at(meaning), v, 1e-5 * std::max(1.0, std::abs(v))) << meaning;
    ++compared;
  }
  EXPECT_GE(compared, 5);

  // No identifier outside the DICOM objects.
  for (const char* file : {"metrics.json", "report.html", "config.toml"})
    EXPECT_EQ(read_file(rq.out_dir / file).find(ct.patient_id), std::string::npos) << file;

  // dciodvfy (dicom3tools) finds no error in either object.
  if (!tool_on_path("dciodvfy")) {
    ADD_FAILURE() << "dciodvfy is not installed: bash scripts/bootstrap installs dicom3tools";
  } else {
    for (const DicomObject& o : r.dicom->objects.objects) {
      const std::string v = command_output("dciodvfy '" + o.file.string() + "'");
      EXPECT_EQ(v.find("Error"), std::string::npos) << o.kind << ":\n" << v;
      EXPECT_NE(v.find(o.kind == "pdf" ? "EncapsulatedPDF" : "ComprehensiveSR"), std::string::npos) << v;
    }
  }

  // A surface's results join the study the PACS finds by accession number
  // or patient ID; a lookup that matches no study is refused.
  EXPECT_EQ(pacs_find_patient_study(node, {ct.accession_number, ""}, run.settings.pacs).study_uid, ct.study_uid);
  EXPECT_EQ(pacs_find_patient_study(node, {"", ct.patient_id}, run.settings.pacs).patient_name, ct.patient_name);
  EXPECT_THROW(pacs_find_patient_study(node, {"NO-SUCH-ACCESSION", ""}, run.settings.pacs), InputError);
  HeadOptions head;
  head.vertices = 3000;
  write_mesh(infant_head(head).mesh, dir / "head.ply");
  CompareRequest surface;
  surface.a = surface.b = (dir / "head.ply").string();
  surface.out_dir = dir / "surface_out";
  surface.dicom.out_dir = dir / "surface_dicom";
  surface.dicom.pacs = node;
  surface.dicom.study.accession_number = ct.accession_number;
  const CompareRun s = run_compare(surface, run);
  ASSERT_TRUE(s.dicom);
  EXPECT_EQ(s.dicom->study_source, "C-FIND");
  for (const DicomObject& o : s.dicom->objects.objects) {
    DcmFileFormat ff;
    ASSERT_TRUE(ff.loadFile(OFFilename(o.file.c_str())).good());
    EXPECT_EQ(dataset_string(*ff.getDataset(), DCM_StudyInstanceUID), ct.study_uid) << o.kind;
    EXPECT_EQ(dataset_string(*ff.getDataset(), DCM_PatientID), ct.patient_id) << o.kind;
  }

  // A follow-up's objects: the same study, and the latest visit's findings.
  FollowUpRequest follow;
  follow.visits = {{(dir / "head.ply").string(), 4.0}, {(dir / "head.ply").string(), 7.0}};
  follow.sex = "F";
  follow.out_dir = dir / "follow_out";
  follow.dicom.out_dir = dir / "follow_dicom";
  follow.dicom.pacs = node;
  follow.dicom.study.patient_id = ct.patient_id;
  const FollowUpRun fu = run_follow_up(follow, run);
  ASSERT_TRUE(fu.dicom);
  ASSERT_EQ(fu.dicom->objects.objects.size(), 2u);
  const std::map<std::string, double> latest = sr_numbers(fu.dicom->objects.objects[1].file);
  for (const Finding& f : fu.latest_findings) {
    if (!std::isfinite(f.value)) continue;
    EXPECT_NEAR(latest.at(finding_code(f.measure).meaning), f.value, 1e-5 * std::max(1.0, std::abs(f.value)))
        << f.measure;
  }
  DcmFileFormat fpdf;
  ASSERT_TRUE(fpdf.loadFile(OFFilename(fu.dicom->objects.objects[0].file.c_str())).good());
  EXPECT_EQ(dataset_string(*fpdf.getDataset(), DCM_StudyInstanceUID), ct.study_uid);

  // `cranio pacs store` again sends nothing twice.
  const RunResult again = run_cranio("pacs store '" + rq.dicom.out_dir.string() +
                                     "' --pacs 127.0.0.1:" + std::to_string(pacs.port()) + ":ORTHANC");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("2 instances: 0 sent, 2 already on the PACS, 2 found there"), std::string::npos)
      << again.out;
}

}  // namespace
}  // namespace cranio::test
