// The normative atlas: recovering a known mean and its variation,
// and the store's behaviour through the CLI (idempotence, privacy, crash
// safety, concurrency, bad input, comparison against the atlas).
#include <gtest/gtest.h>

#include <cranio/atlas.h>
#include <cranio/core.h>
#include <cranio/core/kd_tree.h>
#include <cranio/io.h>
#include <cranio/segmentation.h>
#include <cranio/synth.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>

#include "ct_cases.h"
#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

// A population: known mean plus three smooth modes of variation along the
// radial direction, amplitudes scaled to 4 mm RMS, each under a random pose.
struct Population {
  Mesh mean;
  Eigen::VectorXd amplitude;  // known per-vertex standard deviation of the radial offset, mm
  std::vector<Mesh> heads;    // posed
  std::vector<Similarity> poses;
};

Population make_population(int n, int vertices) {
  Population p;
  HeadOptions o;
  o.vertices = vertices;
  p.mean = infant_head(o).mesh;
  const Eigen::RowVector3d c = p.mean.V.colwise().mean();
  const Eigen::Index nv = p.mean.V.rows();
  MatrixX3d u(nv, 3);
  for (Eigen::Index j = 0; j < nv; ++j) u.row(j) = (p.mean.V.row(j) - c).normalized();
  const Eigen::RowVector3d dirs[3] = {Eigen::RowVector3d(0.6, 0.6, 0.5).normalized(), Eigen::RowVector3d(0, 0, 1),
                                      Eigen::RowVector3d(-0.7, -0.7, 0.1).normalized()};
  Eigen::MatrixXd A(nv, 3);
  for (int k = 0; k < 3; ++k)
    for (Eigen::Index j = 0; j < nv; ++j) A(j, k) = std::exp(-(u.row(j) - dirs[k]).squaredNorm() / (2 * 0.45 * 0.45));
  const double rms = std::sqrt(A.rowwise().squaredNorm().mean());
  A *= 4.0 / rms;
  p.amplitude = A.rowwise().norm();
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d coef(normal(rng), normal(rng), normal(rng));
    Mesh h = p.mean;
    for (Eigen::Index j = 0; j < nv; ++j) h.V.row(j) += (A.row(j) * coef) * u.row(j);
    const Similarity pose = random_similarity({30.0, 30.0, 0.9, 1.1}, static_cast<std::uint64_t>(100 + i));
    p.heads.push_back(transformed(h, pose));
    p.poses.push_back(pose);
  }
  return p;
}

// Mean surface distance after the best similarity alignment of b onto a:
// with random poses that include a scale, size is not recoverable, shape is.
double symmetric_mean_distance(const Mesh& a, const Mesh& b_in) {
  CpdOptions r;
  r.initial_alignment = InitialAlignment::Centroid;
  Mesh b = b_in;
  b.V = register_cpd(b_in.V, a.V, r).moved;
  const SurfaceDistance to_a(a), to_b(b);
  double s = 0.0;
  for (Eigen::Index v = 0; v < a.V.rows(); ++v) s += to_b(a.V.row(v));
  for (Eigen::Index v = 0; v < b.V.rows(); ++v) s += to_a(b.V.row(v));
  return s / static_cast<double>(a.V.rows() + b.V.rows());
}

TEST(Atlas, RecoversAKnownMeanAndItsVariation) {
  const Population p = make_population(30, 5000);
  AtlasOptions o;
  // The population is posed at random (up to 30 degrees each, so up
  // to 60 between two members): allow it past the wrong-frame guard and the
  // quality gate's pose limit, which assume members placed by their frame.
  o.max_rotation_deg = 75.0;
  o.quality.max_pose_deg = 75.0;
  Atlas atlas = start_atlas(p.heads[0], o);
  const Similarity back = p.poses[0].inverse();  // the atlas lives in the first member's frame
  std::vector<double> distance;
  int converged = 0;
  for (int i = 1; i < 30; ++i) {
    const MergeMeasures m = merge_into_atlas(atlas, p.heads[static_cast<std::size_t>(i)], o);
    converged += m.registration_converged ? 1 : 0;
    if ((i + 1) % 10 == 0) distance.push_back(symmetric_mean_distance(transformed(atlas.mesh, back), p.mean));
  }
  std::printf(
      "atlas mean vs known mean after 10, 20, 30 merges: %.3f %.3f %.3f mm (%d of 29 registrations converged)\n",
      distance[0], distance[1], distance[2], converged);
  EXPECT_GE(converged, 27);
  EXPECT_LE(distance[2], 1.0);
  EXPECT_LE(distance[1], distance[0] + 0.1);
  EXPECT_LE(distance[2], distance[1] + 0.1);

  // The std map follows the known amplitude (nearest known-mean vertex).
  const Mesh in_mean_frame = transformed(atlas.mesh, back);
  const KdTree tree(p.mean.V);
  const Eigen::VectorXd sd = atlas.std_mm() / p.poses[0].scale;
  Eigen::VectorXd known(sd.size());
  for (Eigen::Index j = 0; j < sd.size(); ++j) {
    const Eigen::Vector3d q = in_mean_frame.V.row(j);
    known(j) = p.amplitude(tree.nearest(q.data()).first);
  }
  const double ms = sd.mean(), mk = known.mean();
  const double r = ((sd.array() - ms) * (known.array() - mk)).sum() /
                   std::sqrt((sd.array() - ms).square().sum() * (known.array() - mk).square().sum());
  std::printf("atlas std vs known amplitude: Pearson r = %.3f (mean std %.2f mm, known %.2f mm)\n", r, ms, mk);
  EXPECT_GE(r, 0.7);
}

TEST(Atlas, BinsFollowTheEdges) {
  EXPECT_EQ(bin_for(4.0, "F").name(), "F_3-6m");
  EXPECT_EQ(bin_for(0.0, "M").name(), "M_0-3m");
  EXPECT_EQ(bin_for(35.9, "M").name(), "M_24-36m");
  EXPECT_THROW(bin_for(36.0, "F"), InputError);
  EXPECT_THROW(bin_for(5.0, "X"), InputError);
  EXPECT_THROW(bin_for(std::nan(""), "F"), InputError);
  EXPECT_EQ(parse_bin("M_12-18m").age_lo, 12.0);
  EXPECT_THROW(parse_bin("F_1-2m"), InputError);
}

TEST(Atlas, Sha256KnownAnswers) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(std::string(1000, 'a')).substr(0, 16), "41edece42d63e8d9");
}

// RFC 4231 test cases 1, 2 and 6 (a key longer than the block is hashed).
TEST(Atlas, HmacSha256KnownAnswers) {
  EXPECT_EQ(hmac_sha256_hex(std::string(20, '\x0b'), "Hi There"),
            "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7");
  EXPECT_EQ(hmac_sha256_hex("Jefe", "what do ya want for nothing?"),
            "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
  EXPECT_EQ(hmac_sha256_hex(std::string(131, '\xaa'), "Test Using Larger Than Block-Size Key - Hash Key First"),
            "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54");
}

// Small heads written as PLY for the CLI tests.
std::vector<fs::path> write_heads(const ScratchDir& dir, int n) {
  std::vector<fs::path> out;
  for (int i = 0; i < n; ++i) {
    HeadOptions o;
    o.vertices = 3000;
    o.seed = i + 1;
    o.noise_mm = 0.2;
    o.length_mm = 135.0 + 2.0 * (i % 4);
    const fs::path f = dir / ("head_" + std::to_string(i) + ".ply");
    write_mesh(infant_head(o).mesh, f);
    out.push_back(f);
  }
  return out;
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

nlohmann::json list_json(const fs::path& store, const ScratchDir& dir) {
  const RunResult r = run_cranio("atlas list " + q(store) + " --json " + q(dir / "list.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(read_file(dir / "list.json"));
}

TEST(AtlasStore, AddListShowExportRebuildAndIdempotence) {
  ScratchDir dir;
  const auto heads = write_heads(dir, 3);
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  for (const auto& h : heads) {
    const RunResult r = run_cranio("atlas add " + q(store) + " " + q(h) + " --age-months 4 --sex F");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const nlohmann::json l = list_json(store, dir);
  ASSERT_EQ(l["bins"].size(), 1u);
  EXPECT_EQ(l["bins"][0]["bin"], "F_3-6m");
  EXPECT_EQ(l["bins"][0]["members"], 3);
  const RunResult show = run_cranio("atlas show " + q(store) + " --bin F_3-6m");
  EXPECT_EQ(show.exit_code, 0);
  EXPECT_NE(show.out.find("coordinate"), std::string::npos);
  EXPECT_NE(show.out.find("template"), std::string::npos);

  // Re-adding a scan: exit 3, a clear message, nothing changed.
  const std::string before = read_file(store / "catalog.sqlite");
  const RunResult again = run_cranio("atlas add " + q(store) + " " + q(heads[1]) + " --age-months 4 --sex F");
  EXPECT_EQ(again.exit_code, 3);
  EXPECT_NE(again.err.find("in the store already"), std::string::npos) << again.err;
  EXPECT_EQ(list_json(store, dir)["bins"][0]["members"], 3);

  const RunResult exp = run_cranio("atlas export " + q(store) + " --bin F_3-6m -o " + q(dir / "atlas.vtp"));
  ASSERT_EQ(exp.exit_code, 0) << exp.err;
  const Mesh m = read_mesh(dir / "atlas.vtp");
  for (const char* a : {"mean", "std", "count"}) EXPECT_TRUE(m.arrays.count(a)) << a;
  EXPECT_EQ(m.arrays.at("count")(0, 0), 3.0);

  const RunResult rb = run_cranio("atlas rebuild " + q(store) + " --bin F_3-6m --json " + q(dir / "rb.json"));
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_LE(nlohmann::json::parse(read_file(dir / "rb.json"))["max_difference_mm"].get<double>(), 1e-6);
  EXPECT_EQ(run_cranio("atlas check " + q(store)).exit_code, 0);
}

TEST(AtlasStore, DicomInputKeepsNoIdentifyingFields) {
  ScratchDir dir;
  CtPhantomOptions o;
  o.columns = o.rows = 96;
  o.slices = 60;
  o.spacing_mm = {1.9, 1.9, 2.6};
  write_dicom_series(ct_phantom(o).hu, (dir / "ct").string());
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  const RunResult r = run_cranio("atlas add " + q(store) + " " + q(dir / "ct"));  // age and sex from DICOM
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("F_3-6m"), std::string::npos) << r.out;
  const DicomWriteOptions w;  // the identifying values the phantom carries
  for (fs::recursive_directory_iterator it(store), end; it != end; ++it) {
    if (!it->is_regular_file()) continue;
    const std::string bytes = read_file(it->path());
    for (const std::string& secret : {w.patient_name, w.patient_id, w.patient_birth_date, std::string("PHANTOM")})
      EXPECT_EQ(bytes.find(secret), std::string::npos) << secret << " found in " << it->path();
  }
  EXPECT_EQ(r.out.find("PHANTOM"), std::string::npos);
  EXPECT_EQ(r.err.find("PHANTOM"), std::string::npos);
}

TEST(AtlasStore, ConcurrentAddsBothLand) {
  ScratchDir dir;
  const auto heads = write_heads(dir, 3);
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas add " + q(store) + " " + q(heads[0]) + " --age-months 4 --sex F").exit_code, 0);
  const std::string bin = std::string(CRANIO_BINARY);
  const std::string cmd = "(" + bin + " atlas add " + q(store) + " " + q(heads[1]) + " --age-months 4 --sex F > " +
                          q(dir / "a.out") + " 2>&1; echo $? > " + q(dir / "a.rc") + ") & (" + bin + " atlas add " +
                          q(store) + " " + q(heads[2]) + " --age-months 4 --sex F > " + q(dir / "b.out") +
                          " 2>&1; echo $? > " + q(dir / "b.rc") + ") & wait";
  ASSERT_EQ(std::system(("bash -c \"" + cmd + "\"").c_str()), 0);
  EXPECT_EQ(read_file(dir / "a.rc"), "0\n") << read_file(dir / "a.out");
  EXPECT_EQ(read_file(dir / "b.rc"), "0\n") << read_file(dir / "b.out");
  EXPECT_EQ(list_json(store, dir)["bins"][0]["members"], 3);
  EXPECT_EQ(run_cranio("atlas check " + q(store)).exit_code, 0);
  // Both merged from the same state; the one that committed second found
  // its bin changed and merged again: the bin is exactly one of the two
  // serial orders.
  const std::string rev = read_file(store / "bins" / "F_3-6m" / "rev_3.vtp");
  bool matches_a_serial_order = false;
  for (const auto& order : {std::vector<int>{0, 1, 2}, std::vector<int>{0, 2, 1}}) {
    ScratchDir serial;
    ASSERT_EQ(run_cranio("atlas init " + q(serial / "s")).exit_code, 0);
    for (int i : order)
      ASSERT_EQ(run_cranio("atlas add " + q(serial / "s") + " " + q(heads[static_cast<std::size_t>(i)]) +
                           " --age-months 4 --sex F")
                    .exit_code,
                0);
    matches_a_serial_order |= read_file(serial / "s" / "bins" / "F_3-6m" / "rev_3.vtp") == rev;
  }
  EXPECT_TRUE(matches_a_serial_order);
}

TEST(AtlasStore, KillNineNeverLeavesAHalfWrittenStore) {
  ScratchDir dir;
  const auto heads = write_heads(dir, 21);
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas add " + q(store) + " " + q(heads[0]) + " --age-months 4 --sex F").exit_code, 0);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> delay_ms(0, 900);
  int members = 1, killed = 0;
  for (int i = 1; i <= 20; ++i) {
    const std::string cmd = "bash -c \"" + std::string(CRANIO_BINARY) + " atlas add " + q(store) + " " + q(heads[i]) +
                            " --age-months 4 --sex F > /dev/null 2>&1 & pid=\\$!; sleep " +
                            std::to_string(delay_ms(rng) / 1000.0) + "; kill -9 \\$pid 2> /dev/null; wait \\$pid\"";
    const int status = std::system(cmd.c_str());
    killed += status != 0 ? 1 : 0;
    const RunResult check = run_cranio("atlas check " + q(store));
    ASSERT_EQ(check.exit_code, 0) << "after run " << i << ": " << check.out << check.err;
    const int now = list_json(store, dir)["bins"][0]["members"].get<int>();
    // Either the old state or the new one: never anything else.
    EXPECT_TRUE(now == members || now == members + 1) << now << " after " << members;
    members = now;
  }
  std::printf("kill -9: %d of 20 adds killed, %d members landed\n", killed, members - 1);
  EXPECT_GT(killed, 0);
}

// An init killed before its catalog was renamed into place leaves empty
// bins/ and surfaces/ folders and a partial catalog; init must then work on
// the same folder, while a folder holding anything else is still refused.
TEST(AtlasStore, InitFinishesWhatAKilledInitLeft) {
  ScratchDir dir;
  const fs::path store = dir / "store";
  fs::create_directories(store / "bins");
  fs::create_directories(store / "surfaces");
  write_file(store / "catalog.sqlite.partial", "half a database");
  write_file(store / "catalog.sqlite.partial-journal", "half a journal");
  const RunResult init = run_cranio("atlas init " + q(store));
  ASSERT_EQ(init.exit_code, 0) << init.err;
  EXPECT_FALSE(fs::exists(store / "catalog.sqlite.partial"));
  EXPECT_EQ(run_cranio("atlas check " + q(store)).exit_code, 0);
  const fs::path other = dir / "other";
  fs::create_directories(other / "bins");
  write_file(other / "bins" / "keep.txt", "a user's file");
  const RunResult refused = run_cranio("atlas init " + q(other));
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("the folder is not empty"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::exists(other / "bins" / "keep.txt"));
}

TEST(AtlasStore, BadInputChangesNothing) {
  ScratchDir dir;
  const auto heads = write_heads(dir, 2);
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  ASSERT_EQ(run_cranio("atlas add " + q(store) + " " + q(heads[0]) + " --age-months 4 --sex F").exit_code, 0);
  const std::string catalog = read_file(store / "catalog.sqlite");
  auto refused = [&](const std::string& args, const std::string& words) {
    const RunResult r = run_cranio(args);
    EXPECT_EQ(r.exit_code, 3) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
  };
  refused("atlas list " + q(dir / "nowhere"), "not a cranio atlas store");
  refused("atlas show " + q(store) + " --bin F_1-2m", "unknown bin");
  refused("atlas add " + q(store) + " " + q(heads[1]) + " --age-months 50 --sex F", "outside the bins");
  Mesh metres = read_mesh(heads[1]);
  metres.V *= 0.001;
  write_mesh(metres, dir / "metres.ply");
  refused("atlas add " + q(store) + " " + q(dir / "metres.ply") + " --age-months 4 --sex F --units mm",
          "not a head in millimetres");
  // The same scan again, in another frame (other surface bytes, same scan).
  refused("atlas add " + q(store) + " " + q(heads[0]) + " --age-months 4 --sex F --input-frame RAS",
          "in the store already");
  EXPECT_EQ(list_json(store, dir)["bins"][0]["members"], 1);
  EXPECT_EQ(run_cranio("atlas check " + q(store)).exit_code, 0);
  EXPECT_EQ(check_store(store.string()).orphan_files, 0) << "a refused add leaves no file behind";
  // A corrupted catalog is reported, not used.
  ScratchDir other;
  fs::copy(store, other / "store", fs::copy_options::recursive);
  write_file(other / "store" / "catalog.sqlite", std::string(4096, 'x'));
  refused("atlas list " + q(other / "store"), "catalog");
  refused("atlas check " + q(other / "store"), "catalog");
}

// A head flattened by 5 mm against an atlas of normal heads.
TEST(AtlasStore, FlatteningShowsAsTheMostNegativeDeviation) {
  ScratchDir dir;
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init " + q(store)).exit_code, 0);
  for (int i = 0; i < 6; ++i) {
    HeadOptions o;
    o.vertices = 8000;
    o.seed = 10 + i;
    o.length_mm = 133.0 + i;
    o.width_mm = 111.0 + 0.5 * i;
    write_mesh(infant_head(o).mesh, dir / "n.ply");
    ASSERT_EQ(run_cranio("atlas add " + q(store) + " " + q(dir / "n.ply") + " --age-months 5 --sex M").exit_code, 0);
  }
  HeadOptions f;
  f.vertices = 8000;
  f.length_mm = 135.5;
  f.width_mm = 112.0;
  f.flatten_region = "right_posterior";
  f.flatten_depth_mm = 5.0;
  const HeadResult flat = infant_head(f);
  write_mesh(flat.mesh, dir / "flat.ply");
  const RunResult r = run_cranio("compare " + q(dir / "flat.ply") + " --atlas " + q(store) +
                                 " --age-months 5 --sex M -o " + q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(read_file(dir / "out" / "metrics.json"));
  const double peak = m["atlas"]["signed_distance_mm"]["min"].get<double>();
  std::printf("flattened head vs atlas: most negative signed distance %.2f mm\n", peak);
  EXPECT_NEAR(peak, -5.0, 1.5);
  // Where: the deepest point and the lowest z lie over the flattened region.
  const Mesh dev = read_mesh(dir / "out" / "atlas_deviation.vtp");
  const Eigen::VectorXd sd = dev.arrays.at("signed_distance_mm").col(0), z = dev.arrays.at("z").col(0);
  Eigen::Index deepest = 0, lowest = 0;
  sd.minCoeff(&deepest);
  z.minCoeff(&lowest);
  const Mesh scan = read_mesh(dir / "out" / "a_features.vtp");
  // The flattening centre in the comparison's frame: the scan vertex nearest to it.
  const KdTree tree(flat.mesh.V);
  const Eigen::Index centre = tree.nearest(flat.flatten_centre.data()).first;
  const Eigen::RowVector3d c = scan.V.row(centre);
  EXPECT_LE((dev.V.row(deepest) - c).norm(), 35.0);
  EXPECT_LE((dev.V.row(lowest) - c).norm(), 35.0);
  // The report page names the bin and shows the deviation table.
  const std::string html = read_file(dir / "out" / "report.html");
  EXPECT_NE(html.find("M_3-6m"), std::string::npos);
  EXPECT_NE(html.find("Deviation from the norm"), std::string::npos);
  EXPECT_NE(html.find("Relative changed surface area"), std::string::npos);
  // The maps as pictures (headless Chromium: no X display needed).
  if (!tool_on_path("chromium")) GTEST_SKIP() << "SKIPPED: chromium not installed, the pictures are not checked";
  EXPECT_FALSE(m.contains("pictures_skipped")) << m.dump();
  for (const char* png : {"atlas_signed_distance_front.png", "atlas_z_back.png", "a_H_left.png", "dc_H_top.png"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / png)) << png;
    // Embedded in the page (which must open without the files beside it).
    const std::string stem = fs::path(png).stem().string();
    EXPECT_NE(html.find("<img src=\"data:image/png;base64,"), std::string::npos);
    EXPECT_NE(html.find("alt=\"" + stem + "\""), std::string::npos) << png << " not in the report";
  }
}

}  // namespace
}  // namespace cranio::test
