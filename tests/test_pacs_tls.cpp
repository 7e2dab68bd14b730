// DICOM TLS against a real Orthanc configured for it, with a test CA made
// by the test: C-FIND, C-GET, C-MOVE to cranio's storage SCP, and C-STORE
// with Storage Commitment, all over TLS, while the TLS port refuses plain
// DICOM; certificates of another CA, a mismatched key and a missing file
// are refused with exit 3 and one line. Skips visibly without Orthanc or
// the openssl command.
#include <gtest/gtest.h>

#include <cranio/core/error.h>
#include <cranio/pacs.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "archive_support.h"
#include "orthanc_server.h"
#include "test_pki.h"
#include "test_support.h"
// DCMTK: osconfig.h first.
#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

PacsOptions tls_options(const TestPki& pki) {
  PacsOptions o;
  o.tls = true;
  o.tls_certificate = pki.client_cert.string();
  o.tls_private_key = pki.client_key.string();
  o.tls_ca_file = pki.ca.string();
  o.retries = 0;
  o.timeout_s = 10;
  return o;
}

OrthancTls orthanc_tls(const TestPki& pki) {
  return {pki.server_cert, pki.server_key, pki.ca, pki.client_cert, pki.client_key};
}

// The SOP Instance UIDs of the DICOM files in a folder, read back.
std::set<std::string> instance_uids(const fs::path& folder) {
  std::set<std::string> out;
  for (const fs::directory_entry& e : fs::directory_iterator(folder)) {
    DcmFileFormat ff;
    OFString uid;
    if (ff.loadFile(OFFilename(e.path().c_str())).good() &&
        ff.getDataset()->findAndGetOFString(DCM_SOPInstanceUID, uid).good())
      out.insert(uid.c_str());
  }
  return out;
}

// The DICOM files of a phantom's folder (not its truth.json and config.toml).
std::vector<std::string> dicom_files(const fs::path& folder) {
  std::vector<std::string> out;
  for (const fs::directory_entry& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() != ".json" && e.path().extension() != ".toml")
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

#define SKIP_WITHOUT_TLS_TOOLS()                                                                                   \
  if (!OrthancServer::installed()) GTEST_SKIP() << "Orthanc is not installed: bash scripts/bootstrap installs it"; \
  if (!openssl_installed()) GTEST_SKIP() << "openssl is not installed: bash scripts/bootstrap installs it"

TEST(PacsTls, FindGetMoveAndStoreRunOverTlsWithATestCa) {
  SKIP_WITHOUT_TLS_TOOLS();
  ScratchDir dir;
  const TestPki pki = make_test_pki(dir / "pki");
  small_ct(dir / "ct", 5);
  const int cranio_port = free_port();  // C-MOVE's storage SCP and the commitment's answer
  OrthancServer pacs(dir / "orthanc", cranio_port, orthanc_tls(pki));
  pacs.start();
  pacs.load({dir / "ct"});
  const PacsNode node{"127.0.0.1", pacs.port(), "ORTHANC"};
  const PacsOptions o = tls_options(pki);
  PacsOptions plain = o;
  plain.tls = false;
  EXPECT_THROW(pacs_find(node, {}, plain), InputError) << "the TLS port refuses plain DICOM";

  const std::vector<PacsStudy> studies = pacs_find(node, {}, o);
  ASSERT_EQ(studies.size(), 1u);
  ASSERT_EQ(studies[0].series.size(), 1u);
  const std::string study = studies[0].study_uid, series = studies[0].series[0].series_uid;
  const std::vector<std::string> uids = pacs_find_instances(node, study, series, o);
  const std::set<std::string> loaded = instance_uids(dir / "ct");
  ASSERT_EQ(loaded.size(), 80u);
  EXPECT_EQ(std::set<std::string>(uids.begin(), uids.end()), loaded);

  RetrieveRequest rq;
  rq.study_uid = study;
  rq.series_uid = series;
  rq.sop_instance_uids = uids;
  rq.folder = (dir / "get").string();
  const RetrieveResult got = pacs_retrieve(node, rq, o);
  EXPECT_EQ(got.files, 80);
  EXPECT_EQ(instance_uids(dir / "get"), loaded) << "C-GET over TLS";
  rq.method = RetrieveMethod::Move;
  rq.move_port = cranio_port;
  rq.folder = (dir / "move").string();
  const RetrieveResult moved = pacs_retrieve(node, rq, o);
  EXPECT_EQ(moved.files, 80);
  EXPECT_EQ(moved.refused_associations, 0);
  EXPECT_EQ(instance_uids(dir / "move"), loaded) << "C-MOVE: Orthanc's association to cranio's SCP is TLS too";

  small_ct(dir / "results", 6);
  const PacsStoreResult stored = pacs_store(node, {dicom_files(dir / "results"), cranio_port, 30.0}, o);
  EXPECT_EQ(stored.sent, 80);
  EXPECT_EQ(stored.verified, 80) << "found again by C-FIND over TLS";
  EXPECT_EQ(stored.commitment, "committed") << "the N-EVENT-REPORT came back to cranio's TLS listener";
  EXPECT_EQ(pacs_find(node, {}, o).size(), 2u);
}

// `cranio pacs find` with [pacs] from a file: its exit code and stderr.
RunResult pacs_find_with(const fs::path& config, const PacsOptions& o, int port) {
  std::ofstream(config) << "[pacs]\ntls = " << (o.tls ? "true" : "false") << "\ntls_certificate = \""
                        << o.tls_certificate << "\"\ntls_private_key = \"" << o.tls_private_key
                        << "\"\ntls_ca_file = \"" << o.tls_ca_file << "\"\nretries = 0\ntimeout_s = 10\n";
  return run_cranio("--config '" + config.string() + "' pacs find --host 127.0.0.1 --port " + std::to_string(port) +
                    " --called-ae ORTHANC");
}

void expect_refused(const RunResult& r, const std::string& says) {
  EXPECT_EQ(r.exit_code, 3) << r.err << r.out;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
}

TEST(PacsTls, ACertificateOfAnotherCaIsRefusedWithExitThree) {
  SKIP_WITHOUT_TLS_TOOLS();
  ScratchDir dir;
  const TestPki pki = make_test_pki(dir / "pki");
  OrthancServer pacs(dir / "orthanc", free_port(), orthanc_tls(pki));
  pacs.start();
  const PacsOptions good = tls_options(pki);
  const RunResult ok = pacs_find_with(dir / "good.toml", good, pacs.port());
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("0 studies"), std::string::npos) << ok.out;

  PacsOptions intruder = good;  // Orthanc does not trust cranio's certificate
  intruder.tls_certificate = pki.rogue_cert.string();
  intruder.tls_private_key = pki.rogue_key.string();
  expect_refused(pacs_find_with(dir / "intruder.toml", intruder, pacs.port()), "no DICOM TLS association");

  PacsOptions distrust = good;  // cranio does not trust Orthanc's certificate
  distrust.tls_ca_file = pki.rogue_ca.string();
  expect_refused(pacs_find_with(dir / "distrust.toml", distrust, pacs.port()),
                 "not signed by a CA in [pacs] tls_ca_file");

  PacsOptions mismatched = good;
  mismatched.tls_private_key = pki.rogue_key.string();
  expect_refused(pacs_find_with(dir / "mismatched.toml", mismatched, pacs.port()), "does not belong");

  PacsOptions missing = good;
  missing.tls_certificate = (dir / "nowhere.crt").string();
  expect_refused(pacs_find_with(dir / "missing.toml", missing, pacs.port()), "pacs.tls_certificate");
}

}  // namespace
}  // namespace cranio::test
