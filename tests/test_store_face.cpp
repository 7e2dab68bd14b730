// Stored surfaces leave out the face: a store made by
// `atlas init` cuts every added head below the brow before it is stored
// and merged; `atlas init --keep-face` keeps it; the policy is the store's,
// fixed when it is made.
#include <gtest/gtest.h>

#include <cranio/atlas.h>
#include <cranio/io.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

#include <sqlite3.h>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace cranio::test {
namespace {

HeadResult head_with_face() {
  HeadOptions o;
  o.face = true;
  o.vertices = 8000;
  return infant_head(o);
}

Eigen::Vector3d landmark(const HeadResult& h, const std::string& name) {
  for (const Landmark& l : h.landmarks)
    if (l.name == name) return l.position;
  ADD_FAILURE() << name;
  return Eigen::Vector3d::Zero();
}

double nearest_mm(const Mesh& m, const Eigen::Vector3d& p) {
  return std::sqrt((m.V.rowwise() - p.transpose()).rowwise().squaredNorm().minCoeff());
}

// Every surface file the store holds, read back.
std::vector<Mesh> stored_surfaces(const std::filesystem::path& store) {
  std::vector<Mesh> out;
  for (const auto& e : std::filesystem::directory_iterator(store / "surfaces")) out.push_back(read_mesh(e.path()));
  return out;
}

// A refused add leaves a fresh store as it was made: no surface, a
// consistent catalog.
void expect_left_as_made(const std::string& store) {
  EXPECT_TRUE(stored_surfaces(store).empty());
  EXPECT_TRUE(check_store(store).consistent);
}

AddRequest request(const std::string& hash) {
  AddRequest r;
  r.source = "head.ply";
  r.content_hash = hash;
  r.age_months = 6.0;
  r.sex = "F";
  return r;
}

TEST(StoreFace, ADefaultStoreCutsTheFaceBeforeStoringAndMerging) {
  ScratchDir dir;
  const std::string store = (dir / "store").string();
  AtlasOptions o;
  o.store.fsync = false;
  init_store(store, o);
  EXPECT_FALSE(store_keeps_face(store));
  const HeadResult h = head_with_face();
  const AddResult r = add_to_store(store, h.clean, request("a"), o);
  EXPECT_TRUE(r.face.cut);
  EXPECT_TRUE(r.face.found);
  EXPECT_GT(r.face.removed_area_mm2, 5000.0);
  const std::vector<Mesh> stored = stored_surfaces(store);
  ASSERT_EQ(stored.size(), 1u);
  const Atlas atlas = load_atlas(store, r.bin);
  for (const char* gone : {"pronasale", "subnasale", "gnathion", "orbitale_left"}) {
    EXPECT_GT(nearest_mm(stored[0], landmark(h, gone)), 5.0) << gone;
    EXPECT_GT(nearest_mm(atlas.mesh, landmark(h, gone)), 5.0) << gone;
  }
  // The vault is there: its top, within the template's decimation.
  const Eigen::Index top = [&] {
    Eigen::Index i = 0;
    h.clean.V.col(2).maxCoeff(&i);
    return i;
  }();
  EXPECT_LT(nearest_mm(stored[0], h.clean.V.row(top).transpose()), 1e-9);
}

TEST(StoreFace, KeepFaceKeepsItAndTheCliSaysWhich) {
  ScratchDir dir;
  const HeadResult h = head_with_face();
  write_mesh(h.clean, dir / "head.ply");
  const RunResult init = run_cranio("atlas init " + (dir / "kept").string() + " --keep-face");
  ASSERT_EQ(init.exit_code, 0) << init.err;
  EXPECT_NE(init.out.find("faces kept"), std::string::npos) << init.out;
  EXPECT_TRUE(store_keeps_face((dir / "kept").string()));
  const RunResult add = run_cranio("--json " + (dir / "add.json").string() + " atlas add " + (dir / "kept").string() +
                                   " " + (dir / "head.ply").string() + " --age-months 6 --sex F");
  ASSERT_EQ(add.exit_code, 0) << add.err;
  const std::vector<Mesh> stored = stored_surfaces(dir / "kept");
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_LT(nearest_mm(stored[0], landmark(h, "pronasale")), 1e-6);
  std::ifstream in(dir / "add.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["face"]["cut"].get<bool>());
  // The default store, through the CLI: the face is cut, and stdout says so.
  ASSERT_EQ(run_cranio("atlas init " + (dir / "cut").string()).exit_code, 0);
  const RunResult add2 =
      run_cranio("atlas add " + (dir / "cut").string() + " " + (dir / "head.ply").string() + " --age-months 6 --sex F");
  ASSERT_EQ(add2.exit_code, 0) << add2.err;
  EXPECT_NE(add2.out.find("face: cut below the brow"), std::string::npos) << add2.out;
  EXPECT_GT(nearest_mm(stored_surfaces(dir / "cut")[0], landmark(h, "pronasale")), 5.0);
}

TEST(StoreFace, AStoreRefusesOtherFaceCutParametersAndLeavesNothingBehind) {
  ScratchDir dir;
  const std::string store = (dir / "store").string();
  AtlasOptions o;
  o.store.fsync = false;
  init_store(store, o);
  AtlasOptions other = o;
  other.face_cut.tilt_deg = 15.0;
  try {
    (void)add_to_store(store, head_with_face().clean, request("b"), other);
    FAIL() << "added under other face-cut parameters";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("face_cut"), std::string::npos) << e.what();
  }
  expect_left_as_made(store);
}

// A store whose face cut was recorded by an earlier method (its parameters
// without the method line) refuses adds, naming the fix.
TEST(StoreFace, AStoreCutByAnEarlierMethodRefusesAddsAndLeavesNothingBehind) {
  ScratchDir dir;
  const std::string store = (dir / "store").string();
  AtlasOptions o;
  o.store.fsync = false;
  init_store(store, o);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir / "store" / "catalog.sqlite").c_str(), &db), SQLITE_OK);
  // The recorded text with its first line (the method) removed.
  const char* sql = "UPDATE meta SET value = substr(value, instr(value, char(10)) + 1) WHERE key = 'face_cut'";
  EXPECT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  try {
    (void)add_to_store(store, head_with_face().clean, request("b"), o);
    FAIL() << "added to a store cut by an earlier method";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("earlier face cut"), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find("atlas init"), std::string::npos) << e.hint();
  }
  expect_left_as_made(store);
}

// A face whose brow is not where it must be (here: the brow is searched in
// only the top 5 % of the height) is refused with the reason, not stored
// with its face, and the store is left as it was.
TEST(StoreFace, AFaceWithoutABrowIsRefusedAndNothingIsStored) {
  ScratchDir dir;
  const std::string store = (dir / "store").string();
  AtlasOptions o;
  o.store.fsync = false;
  o.face_cut.max_glabella_depth_fraction = 0.05;
  init_store(store, o);
  const FaceCut cut = store_face_cut(head_with_face().clean, o);
  EXPECT_EQ(cut.status, FaceCutStatus::NoBrow) << cut.reason;
  try {
    (void)add_to_store(store, head_with_face().clean, request("c"), o);
    FAIL() << "a face without a brow was stored";
  } catch (const FaceCutError& e) {
    EXPECT_NE(std::string(e.what()).find("no brow was found in the top 5 %"), std::string::npos) << e.what();
    EXPECT_NE(e.hint().find("--keep-face"), std::string::npos) << e.hint();
  }
  expect_left_as_made(store);
  // A head without a face is stored whole, and says so.
  const AddResult whole = add_to_store(store, infant_head(HeadOptions{}).clean, request("d"), o);
  EXPECT_TRUE(whole.face.cut);
  EXPECT_FALSE(whole.face.found);
}

}  // namespace
}  // namespace cranio::test
