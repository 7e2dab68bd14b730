// Privacy by default: subject keys are stored only as an HMAC under the
// store's key file, which stays outside the store; the store is readable by
// its owner (or group) only; ages are completed tenths of a month, and the
// birth-date path to an age leaves no date behind.
#include <grp.h>
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cranio/core/civil_date.h>
#include <cranio/core/hash.h>
#include <cranio/core/privacy.h>
#include <cranio/core/text_format.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <fstream>
#include <functional>
#include <set>
#include <thread>

#include "test_support.h"

namespace cranio::test {
namespace {
namespace fs = std::filesystem;

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

// Column 0 of every row of `sql` in the store's catalog, as text.
std::vector<std::string> catalog_column(const fs::path& store, const std::string& sql) {
  sqlite3* db = nullptr;
  std::vector<std::string> out;
  if (sqlite3_open_v2((store / "catalog.sqlite").c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    ADD_FAILURE() << "cannot open the catalog of " << store;
    return out;
  }
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  while (st != nullptr && sqlite3_step(st) == SQLITE_ROW) {
    const unsigned char* t = sqlite3_column_text(st, 0);
    out.emplace_back(t != nullptr ? reinterpret_cast<const char*>(t) : "");
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

// Every byte of every file under `folder` (catalog, its journal, surfaces).
bool folder_contains(const fs::path& folder, const std::string& text) {
  for (fs::recursive_directory_iterator it(folder), end; it != end; ++it)
    if (it->is_regular_file() && read_file(it->path()).find(text) != std::string::npos) return true;
  return false;
}

fs::path write_head(const ScratchDir& dir, int seed) {
  HeadOptions o;
  o.vertices = 3000;
  o.seed = seed;
  o.noise_mm = 0.2;
  const fs::path f = dir / ("head_" + std::to_string(seed) + ".ply");
  write_mesh(infant_head(o).mesh, f);
  return f;
}

TEST(Privacy, AgesAreCompletedTenthsOfAMonth) {
  EXPECT_DOUBLE_EQ(completed_tenth_months(3.0), 3.0);  // "003M" stays 3.0
  EXPECT_DOUBLE_EQ(completed_tenth_months(90.0 / 30.4375), 2.9);
  EXPECT_DOUBLE_EQ(completed_tenth_months(4.37), 4.3);
  EXPECT_TRUE(std::isnan(completed_tenth_months(std::numeric_limits<double>::quiet_NaN())));
}

TEST(Privacy, DicomDatesCountDaysOnTheGregorianCalendar) {
  EXPECT_EQ(days_from_civil(1970, 1, 1), 0);
  EXPECT_EQ(dicom_date_days("20240301").value() - dicom_date_days("20240228").value(), 2);  // leap year
  EXPECT_EQ(dicom_date_days("21000301").value() - dicom_date_days("21000228").value(), 1);  // not one
  EXPECT_EQ(dicom_date_days("20000301").value() - dicom_date_days("20000228").value(), 2);  // 400-year rule
  for (const char* d : {"19991231", "20000229", "20260401", "18991231"})
    EXPECT_EQ(civil_from_days(dicom_date_days(d).value()), d);
  for (const char* bad : {"", "2024", "20241301", "20240100", "2024-03-01"}) EXPECT_FALSE(dicom_date_days(bad)) << bad;
  EXPECT_DOUBLE_EQ(365.25 / 12.0, kDaysPerMonth);
}

// A subject key such as an MRN never reaches the store: the subjects and
// scans tables hold "S-" and a keyed hash; the same key in the same store
// gives the same pseudonym, and another store's secret another one.
TEST(Privacy, SubjectKeysAreStoredAsKeyedHashes) {
  ScratchDir dir;
  const fs::path a = write_head(dir, 1), b = write_head(dir, 2);
  const std::string mrn = "MRN0042917";
  for (const char* s : {"s1", "s2"}) ASSERT_EQ(run_cranio("atlas init " + q(dir / s)).exit_code, 0);
  for (const fs::path& head : {a, b}) {
    const RunResult r =
        run_cranio("atlas add " + q(dir / "s1") + " " + q(head) + " --age-months 4.37 --sex F --subject " + mrn);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find(mrn), std::string::npos) << r.out;
  }
  ASSERT_EQ(
      run_cranio("atlas add " + q(dir / "s2") + " " + q(a) + " --age-months 4 --sex F --subject " + mrn).exit_code, 0);
  EXPECT_FALSE(folder_contains(dir / "s1", mrn));
  EXPECT_FALSE(folder_contains(dir / "s2", mrn));
  const std::vector<std::string> k1 = catalog_column(dir / "s1", "SELECT DISTINCT subject FROM scans");
  const std::vector<std::string> k2 = catalog_column(dir / "s2", "SELECT DISTINCT subject FROM scans");
  ASSERT_EQ(k1.size(), 1u);  // both scans of the one subject under one pseudonym
  ASSERT_EQ(k2.size(), 1u);
  EXPECT_EQ(k1[0].rfind("S-", 0), 0u) << k1[0];
  EXPECT_EQ(k1[0].size(), 18u) << k1[0];
  EXPECT_NE(k1[0], k2[0]) << "the keyed hash must depend on the store's secret";
  // Ages as stored: completed tenths (4.37 -> 4.3).
  for (const std::string& age : catalog_column(dir / "s1", "SELECT age_months FROM scans"))
    EXPECT_DOUBLE_EQ(std::stod(age), 4.3);
  // --keep-identifiers stores the key as given.
  ASSERT_EQ(run_cranio("atlas init " + q(dir / "s3")).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas add " + q(dir / "s3") + " " + q(a) +
                       " --age-months 4 --sex F --keep-identifiers "
                       "--subject " +
                       mrn)
                .exit_code,
            0);
  EXPECT_EQ(catalog_column(dir / "s3", "SELECT subject FROM scans"), std::vector<std::string>{mrn});
}

// A CT without PatientAge: the age comes from StudyDate - PatientBirthDate
// (90 days: 2.957 months, stored as 2.9, so bin 0-3 months), and neither
// date is kept anywhere in the store or printed.
TEST(Privacy, BirthDatePathGivesTheAgeAndKeepsNoDate) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.columns = o.rows = 96;
  o.slices = 60;
  o.spacing_mm = {1.9, 1.9, 2.6};
  DicomWriteOptions w;
  w.patient_age = "";
  w.patient_birth_date = "20260101";
  w.study_date = "20260401";
  write_dicom_series(ct_phantom(o).hu, (dir / "ct").string(), w);
  const VolumeRead read = read_volume((dir / "ct").string());
  EXPECT_DOUBLE_EQ(read.demographics.age_months, 2.9);
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  const RunResult r = run_cranio("--json " + q(dir / "add.json") + " atlas add " + q(store) + " " + q(dir / "ct"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("F_0-3m"), std::string::npos) << r.out;
  for (const std::string& date : {w.patient_birth_date, w.study_date, std::string("2026-01-01")}) {
    EXPECT_FALSE(folder_contains(store, date)) << date;
    EXPECT_EQ(r.out.find(date), std::string::npos) << date;
    EXPECT_EQ(read_file(dir / "add.json").find(date), std::string::npos) << date;
  }
  for (const std::string& age : catalog_column(store, "SELECT age_months FROM scans"))
    EXPECT_DOUBLE_EQ(std::stod(age), 2.9);
}

// metrics.json names its inputs by content hash, not path; the surface
// summary names no input path or series UID; both only with
// --keep-identifiers.
TEST(Privacy, SummariesAndMetricsNameNoPathOrUid) {
  ScratchDir dir;
  fs::create_directories(dir / "smith_john");
  const fs::path a = dir / "smith_john" / "smith_pre.ply", b = dir / "smith_john" / "smith_post.ply";
  fs::copy_file(write_head(dir, 1), a);
  fs::copy_file(write_head(dir, 2), b);
  ASSERT_EQ(run_cranio("compare " + q(a) + " " + q(b) + " -o " + q(dir / "out")).exit_code, 0);
  const std::string metrics = read_file(dir / "out" / "metrics.json");
  EXPECT_EQ(metrics.find("smith"), std::string::npos);
  const auto m = nlohmann::json::parse(metrics);
  EXPECT_EQ(m["inputs"]["a"], "sha256:" + sha256_hex(read_file(a)).substr(0, 16));
  ASSERT_EQ(run_cranio("compare " + q(a) + " " + q(b) + " --keep-identifiers -o " + q(dir / "named")).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "named" / "metrics.json"))["inputs"]["a"], a.string());

  CtPhantomOptions o;
  o.columns = o.rows = 64;
  o.slices = 40;
  o.spacing_mm = {2.8, 2.8, 3.9};
  write_dicom_series(ct_phantom(o).hu, (dir / "smith_john" / "ct").string());
  const std::string uid = read_volume((dir / "smith_john" / "ct").string()).series.uid;
  ASSERT_FALSE(uid.empty());
  const std::string cmd = "surface " + q(dir / "smith_john" / "ct") + " -o " + q(dir / "smith_skin.ply");
  const RunResult sr = run_cranio("-v --json " + q(dir / "s.json") + " " + cmd);
  ASSERT_EQ(sr.exit_code, 0) << sr.err;
  EXPECT_NE(sr.err.find("reading the volume"), std::string::npos) << sr.err;  // the log is on
  EXPECT_EQ(sr.err.find("smith_john"), std::string::npos) << sr.err;          // and names no input path
  const std::string summary = read_file(dir / "s.json");
  EXPECT_EQ(summary.find("smith_john"), std::string::npos) << summary;
  EXPECT_EQ(summary.find(uid), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(summary)["output"], "smith_skin.ply");
  ASSERT_EQ(run_cranio("--json " + q(dir / "k.json") + " " + cmd + " --keep-identifiers").exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "k.json"))["series_uid"], uid);
}

// Errors about DICOM series name them by key: no UID, and no free text
// (SeriesDescription can hold a name). The key is what --series takes.
TEST(Privacy, SeriesErrorsNameNoUidAndNoDescription) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.columns = o.rows = 48;
  o.slices = 24;
  o.spacing_mm = {3.5, 3.5, 5.0};
  const CtPhantom p = ct_phantom(o);
  DicomWriteOptions wa, wb;
  wa.seed = 1;
  wb.seed = 2;
  wa.series_description = wb.series_description = "SMITH JOHN head";
  const DicomWriteResult a = write_dicom_series(p.hu, (dir / "study" / "a").string(), wa);
  const DicomWriteResult b = write_dicom_series(p.hu, (dir / "study" / "b").string(), wb);
  const std::string surface = "surface " + q(dir / "study") + " -o " + q(dir / "skin.ply");
  const RunResult two = run_cranio(surface);
  EXPECT_EQ(two.exit_code, 3);
  EXPECT_NE(two.err.find("2 series qualify"), std::string::npos) << two.err;
  EXPECT_NE(two.err.find(series_key(a.series_uid)), std::string::npos) << two.err;
  EXPECT_NE(two.err.find(series_key(b.series_uid)), std::string::npos) << two.err;
  for (const RunResult& r : {two, run_cranio(surface + " --series 1.2.3.4")}) {
    EXPECT_EQ(r.err.find("SMITH"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(a.series_uid), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(b.series_uid), std::string::npos) << r.err;
  }
  // The key the message gave selects the series.
  const RunResult chosen = run_cranio(surface + " --series " + series_key(b.series_uid));
  EXPECT_EQ(chosen.exit_code, 0) << chosen.err;
  EXPECT_TRUE(fs::exists(dir / "skin.ply"));
  // A slice cut short: no UID in that message either.
  const std::string bytes = read_file(a.files[3]);
  write_file(a.files[3], bytes.substr(0, bytes.size() * 6 / 10));
  const RunResult cut = run_cranio(surface + " --series " + series_key(a.series_uid));
  EXPECT_EQ(cut.exit_code, 3) << cut.err;
  EXPECT_EQ(cut.err.find(a.series_uid), std::string::npos) << cut.err;
}

// The subject IDs of a 10^6 space, as an MRN space would be: "MRN" and six digits.
std::string mrn(int i) {
  return strf("MRN%06d", i);
}

// The IDs of the 10^6 space whose `key_of` is a stored key, on two threads.
std::vector<int> brute_force(const std::set<std::string>& stored,
                             const std::function<std::vector<std::string>(const std::string&)>& keys_of) {
  std::vector<int> found[2];
  const auto part = [&](int t) {
    for (int i = t; i < 1000000; i += 2)
      for (const std::string& k : keys_of(mrn(i)))
        if (stored.count(k)) found[t].push_back(i);
  };
  std::thread other(part, 1);
  part(0);
  other.join();
  found[0].insert(found[0].end(), found[1].begin(), found[1].end());
  std::sort(found[0].begin(), found[0].end());
  return found[0];
}

// What a copy of the store alone gives: its secret-like meta values (64 hex
// digits: a salt, a check value), each tried as a salt and as an HMAC key.
std::vector<int> links_without_key(const fs::path& store, const std::set<std::string>& stored) {
  std::vector<std::string> secrets;
  for (const std::string& v : catalog_column(store, "SELECT value FROM meta"))
    if (v.size() == 64 && v.find_first_not_of("0123456789abcdef") == std::string::npos) secrets.push_back(v);
  EXPECT_FALSE(secrets.empty());
  return brute_force(stored, [&](const std::string& id) {
    std::vector<std::string> keys;
    for (const std::string& s : secrets) {
      keys.push_back("S-" + sha256_hex(s + "\nsubject\n" + id).substr(0, 16));
      keys.push_back("S-" + hmac_sha256_hex(s, "subject\n" + id).substr(0, 16));
    }
    return keys;
  });
}

// A store made before keyed pseudonyms: its salt in meta, its subject keys
// "S-" and salted SHA-256, no key file.
void make_legacy(const fs::path& store, const std::string& salt) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((store / "catalog.sqlite").c_str(), &db), SQLITE_OK);
  const std::string legacy = "S-" + sha256_hex(salt + "\nsubject\n" + mrn(424242)).substr(0, 16);
  const std::string sql =
      "DELETE FROM meta WHERE key IN ('pseudonym', 'key_layers', 'key_check');"
      "INSERT INTO meta VALUES ('ledger_salt', '" +
      salt +
      "');"
      "UPDATE scans SET subject = '" +
      legacy +
      "';"
      "UPDATE subjects SET key = '" +
      legacy + "';";
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

std::set<std::string> subject_keys(const fs::path& store) {
  const std::vector<std::string> v = catalog_column(store, "SELECT DISTINCT subject FROM scans");
  return {v.begin(), v.end()};
}

std::string add_cmd(const fs::path& store, const fs::path& head, const std::string& subject) {
  return "atlas add " + q(store) + " " + q(head) + " --age-months 4 --sex F --subject " + subject;
}

// A store made before keyed pseudonyms is refused for linking until it is
// re-keyed; `atlas rekey` makes its key file and keeps its subjects linked,
// as does a rotation; and then a copy of the store without the key file
// links no ID of a million, while the key finds the one subject.
TEST(Privacy, ACopyOfAReKeyedStoreWithoutItsKeyLinksNoneOfAMillionIds) {
  ScratchDir dir;
  const fs::path store = dir / "store", key = dir / "store.key";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  ASSERT_EQ(run_cranio(add_cmd(store, write_head(dir, 1), mrn(424242))).exit_code, 0);
  fs::remove(key);
  const std::string salt = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";
  make_legacy(store, salt);
  // The legacy scheme is undone by its own salt: a brute force finds the ID.
  EXPECT_EQ(subject_keys(store).count("S-" + sha256_hex(salt + "\nsubject\n" + mrn(424242)).substr(0, 16)), 1u);
  const RunResult refused = run_cranio(add_cmd(store, write_head(dir, 2), mrn(424242)));
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find("cranio atlas rekey"), std::string::npos) << refused.err;

  const RunResult rekey = run_cranio("atlas rekey " + q(store));
  ASSERT_EQ(rekey.exit_code, 0) << rekey.err;
  EXPECT_NE(rekey.out.find("1 subject keys (1 scans)"), std::string::npos) << rekey.out;
  EXPECT_EQ(fs::status(key).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  ASSERT_EQ(run_cranio(add_cmd(store, write_head(dir, 2), mrn(424242))).exit_code, 0);
  EXPECT_EQ(subject_keys(store).size(), 1u) << "the re-keyed subject must link its next scan";
  ASSERT_EQ(run_cranio("atlas rekey " + q(store) + " --rotate").exit_code, 0);
  ASSERT_EQ(run_cranio(add_cmd(store, write_head(dir, 3), mrn(424242))).exit_code, 0);
  const std::set<std::string> keys = subject_keys(store);
  ASSERT_EQ(keys.size(), 1u) << "the rotated subject must link its next scan";
  EXPECT_EQ(catalog_column(store, "SELECT COUNT(*) FROM scans"), std::vector<std::string>{"3"});

  EXPECT_EQ(links_without_key(store, keys), std::vector<int>{});
  const PseudonymKey k = store_key(store.string(), {});
  EXPECT_EQ(k.keys.size(), 2u);
  EXPECT_EQ(brute_force(keys, [&](const std::string& id) { return std::vector<std::string>{subject_key(k, id)}; }),
            std::vector<int>{424242});

  // Without its key file the store is still read, checked and added to, but
  // a subject cannot be linked.
  fs::rename(key, dir / "elsewhere.key");
  const RunResult check = run_cranio("atlas check " + q(store));
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NE(check.out.find("key file is missing"), std::string::npos) << check.out;
  const RunResult linkless = run_cranio(add_cmd(store, write_head(dir, 4), mrn(424242)));
  EXPECT_EQ(linkless.exit_code, 6);
  EXPECT_NE(linkless.err.find("key file is missing"), std::string::npos) << linkless.err;
  EXPECT_EQ(run_cranio("atlas add " + q(store) + " " + q(write_head(dir, 4)) + " --age-months 4 --sex F").exit_code, 0);
  // Another store's key is refused, not used.
  ASSERT_EQ(run_cranio("atlas init " + q(dir / "other")).exit_code, 0);
  std::ofstream(dir / "other.toml") << "[privacy]\nkey_file = \"" << (dir / "other.key").string() << "\"\n";
  const RunResult foreign =
      run_cranio("--config " + q(dir / "other.toml") + " " + add_cmd(store, write_head(dir, 5), mrn(424242)));
  EXPECT_EQ(foreign.exit_code, 3);
  EXPECT_NE(foreign.err.find("not this store's key"), std::string::npos) << foreign.err;
}

fs::perms mode_of(const fs::path& p) {
  return fs::symlink_status(p).permissions() & (fs::perms::all | fs::perms::set_gid);
}

// Every folder of a store is 0700 and every file 0600 (its catalog's WAL
// included); its key file, beside it, 0600; `atlas check` names a file that
// anyone can read, and passes once it is private again.
TEST(Privacy, AStoreIsReadableByItsOwnerOnly) {
  ScratchDir dir;
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  ASSERT_EQ(run_cranio(add_cmd(store, write_head(dir, 1), "s1")).exit_code, 0);
  ASSERT_EQ(run_cranio(add_cmd(store, write_head(dir, 2), "s2")).exit_code, 0);
  int folders = 0, files = 0;
  EXPECT_EQ(mode_of(store), fs::perms::owner_all);
  for (fs::recursive_directory_iterator it(store), end; it != end; ++it) {
    if (it->is_directory()) {
      ++folders;
      EXPECT_EQ(mode_of(it->path()), fs::perms::owner_all) << it->path();
    } else {
      ++files;
      EXPECT_EQ(mode_of(it->path()), fs::perms::owner_read | fs::perms::owner_write) << it->path();
    }
  }
  EXPECT_GE(folders, 3);  // bins, bins/F_3-6m, surfaces
  EXPECT_GE(files, 4);    // catalog, a revision, two surfaces
  EXPECT_EQ(mode_of(dir / "store.key"), fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(run_cranio("atlas check " + q(store)).exit_code, 0);
  fs::permissions(store / "surfaces", fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
  const RunResult open = run_cranio("atlas check " + q(store));
  EXPECT_EQ(open.exit_code, 3);
  EXPECT_NE(open.out.find("can be read by every user of the machine (first: surfaces)"), std::string::npos) << open.out;
  fs::permissions(store / "surfaces", fs::perms::owner_all);
  fs::permissions(dir / "store.key", fs::perms::others_read, fs::perm_options::add);
  const RunResult key = run_cranio("atlas check " + q(store));
  EXPECT_EQ(key.exit_code, 3);
  EXPECT_NE(key.out.find("key file: the key file can be read by every user"), std::string::npos) << key.out;
}

// [atlas.store] group: folders 2770 and files 0660, owned by the group.
TEST(Privacy, AGroupStoreIsReadableByItsGroupOnly) {
  ScratchDir dir;
  const struct group* g = ::getgrgid(::getegid());
  ASSERT_NE(g, nullptr);
  const fs::path store = dir / "store";
  std::ofstream(dir / "group.toml") << "[atlas.store]\ngroup = \"" << g->gr_name << "\"\n";
  std::ofstream(dir / "nogroup.toml") << "[atlas.store]\ngroup = \"no-such-group-cranio\"\n";
  const std::string set = "--config " + q(dir / "group.toml") + " ";
  ASSERT_EQ(run_cranio(set + "atlas init " + q(store)).exit_code, 0);
  ASSERT_EQ(run_cranio(set + add_cmd(store, write_head(dir, 1), "s1")).exit_code, 0);
  const fs::perms folder = fs::perms::owner_all | fs::perms::group_all | fs::perms::set_gid;
  const fs::perms file =
      fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::group_write;
  EXPECT_EQ(mode_of(store), folder);
  for (fs::recursive_directory_iterator it(store), end; it != end; ++it) {
    EXPECT_EQ(mode_of(it->path()), it->is_directory() ? folder : file) << it->path();
    struct stat st {};
    ASSERT_EQ(::stat(it->path().c_str(), &st), 0);
    EXPECT_EQ(st.st_gid, g->gr_gid) << it->path();
  }
  EXPECT_EQ(mode_of(dir / "store.key"), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  EXPECT_EQ(run_cranio("atlas check " + q(store)).exit_code, 0);
  const RunResult nogroup = run_cranio("--config " + q(dir / "nogroup.toml") + " atlas init " + q(dir / "s2"));
  EXPECT_EQ(nogroup.exit_code, 6);
  EXPECT_NE(nogroup.err.find("no group named no-such-group-cranio"), std::string::npos) << nogroup.err;
}

// A store path that cannot be made exits 6, naming the folder and the cause,
// with a hint, and leaves nothing behind.
TEST(Privacy, AnUncreatableStorePathExitsSixWithTheCause) {
  ScratchDir dir;
  std::ofstream(dir / "afile") << "x";
  const RunResult file = run_cranio("atlas init " + q(dir / "afile" / "store"));
  EXPECT_EQ(file.exit_code, 6) << file.err;
  EXPECT_NE(file.err.find("cannot create the store folder (" + (dir / "afile").string() + " is a file, not a folder)"),
            std::string::npos)
      << file.err;
  EXPECT_NE(file.err.find("Hint: "), std::string::npos) << file.err;
  const RunResult proc = run_cranio("atlas init /proc/cranio-no-such/store");
  EXPECT_EQ(proc.exit_code, 6) << proc.err;
  EXPECT_NE(proc.err.find("/proc/cranio-no-such/store: cannot create the store folder ("), std::string::npos)
      << proc.err;
  EXPECT_NE(proc.err.find("Hint: "), std::string::npos) << proc.err;
  EXPECT_FALSE(fs::exists(dir / "afile.key"));
  EXPECT_FALSE(fs::exists("/proc/cranio-no-such/store.key"));
}

}  // namespace
}  // namespace cranio::test
