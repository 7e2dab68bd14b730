// The atlas's quality gate (docs/atlas.md, "Quality gate"): a member is
// merged only if its registration landed it on the mean. Members that
// register badly but "converge" (the wrong pose, another shape) are
// refused with the figures, and the atlas is left as it was.
#include <gtest/gtest.h>

#include <cranio/atlas.h>
#include <cranio/io.h>
#include <cranio/synth.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <numbers>

#include "registration_cases.h"
#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

Mesh head(int seed, double length_mm) {
  HeadOptions o;
  o.seed = seed;
  o.vertices = 4000;
  o.length_mm = length_mm;
  o.noise_mm = 0.2;
  return infant_head(o).mesh;
}

AtlasOptions options() {
  AtlasOptions o;
  o.template_decimation = decimated_to(3000);
  o.member_decimation = decimated_to(3000);
  return o;
}

// A bin of three similar heads; what it holds before a refused add.
struct Bin {
  Atlas atlas;
  Eigen::MatrixXd mean;
  int members = 0;
};

Bin three_heads(const AtlasOptions& o) {
  Bin b;
  b.atlas = start_atlas(head(1, 134.0), o);
  for (int s = 2; s <= 3; ++s) {
    const MergeMeasures m = merge_into_atlas(b.atlas, head(s, 132.0 + s), o);
    EXPECT_TRUE(m.quality.passed) << m.quality.failures;
    std::printf("member %d: rms %.3f mm, overlap %.3f, turned %.2f deg\n", s, m.quality.rms_mm, m.quality.overlap,
                m.quality.rotation_deg);
  }
  b.mean = b.atlas.mesh.V;
  b.members = b.atlas.members;
  return b;
}

// The member is refused by the gate, naming `words`, and the atlas is the
// same as before.
void expect_refused(Bin& b, const Mesh& member, const AtlasOptions& o, const std::string& words) {
  try {
    (void)merge_into_atlas(b.atlas, member, o);
    ADD_FAILURE() << "merged, but it should have been refused for " << words;
  } catch (const QualityGateError& e) {
    std::printf("refused: %s\n", e.problem().c_str());
    EXPECT_FALSE(e.quality().passed);
    EXPECT_NE(e.problem().find(words), std::string::npos) << e.problem();
    EXPECT_EQ(e.context().role, "member");
  }
  EXPECT_EQ(b.atlas.members, b.members);
  EXPECT_EQ(b.atlas.mesh.V, b.mean) << "a refused member changed the mean";
}

}  // namespace

// A member placed 30 degrees off by a wrong frame: the registration turns
// it back and converges, but no member placed by its frame needs that.
TEST(AtlasQuality, AMemberTurnedByAWrongFrameIsRefused) {
  const AtlasOptions o = options();
  Bin b = three_heads(o);
  expect_refused(b, turned(head(4, 136.0), 30.0, Eigen::Vector3d(0.3, 1.0, 0.2)), o, "turned by");
}

// Another shape entirely (an elongated ellipsoid, as a wrongly cut surface
// is to the others): it converges far off the mean.
TEST(AtlasQuality, AMemberThatLandsFarOffTheMeanIsRefused) {
  const AtlasOptions o = options();
  Bin b = three_heads(o);
  const Mesh odd = ellipsoid(Eigen::Vector3d(40.0, 95.0, 45.0), 40).mesh;
  expect_refused(b, odd, o, "registration rms");
}

// The limits are relative to the bin's members: a member like them passes,
// and with the gate off the same odd member is merged (the old behaviour).
TEST(AtlasQuality, LimitsFollowTheBinAndTheGateCanBeTurnedOff) {
  AtlasOptions o = options();
  Bin b = three_heads(o);
  const MergeMeasures ok = merge_into_atlas(b.atlas, head(5, 135.0), o);
  EXPECT_TRUE(ok.quality.passed) << ok.quality.failures;
  ASSERT_TRUE(std::isfinite(ok.quality.bin_median_rms_mm));
  EXPECT_NEAR(ok.quality.rms_limit_mm, std::min(o.quality.max_rms_mm, 3.0 * ok.quality.bin_median_rms_mm), 1e-12);
  EXPECT_GE(ok.quality.overlap, 0.9);
  o.quality.enabled = false;
  const MergeMeasures odd = merge_into_atlas(b.atlas, ellipsoid(Eigen::Vector3d(40.0, 95.0, 45.0), 40).mesh, o);
  EXPECT_FALSE(odd.quality.passed) << "the figures still say it failed";
  EXPECT_EQ(b.atlas.members, 5) << "but with the gate off it was merged";
}

// Through the CLI: `atlas add` exits 3 with the figures on one line, and
// the bin keeps its members. The store keeps faces, so that the gate is what
// refuses: pitched 30 degrees, the faceless head's profile reads as a face
// whose brow is missing, and a store that cuts faces refuses it before the
// registration (StoreFace.AFaceWithoutABrowIsRefusedAndNothingIsStored).
TEST(AtlasQuality, AtlasAddRefusesAMisregisteredMember) {
  ScratchDir dir;
  const fs::path store = dir / "store";
  ASSERT_EQ(run_cranio("atlas init '" + store.string() + "' --keep-face").exit_code, 0);
  for (int s = 1; s <= 3; ++s) {
    write_mesh(head(s, 132.0 + s), dir / ("h" + std::to_string(s) + ".ply"));
    const RunResult r = run_cranio("atlas add '" + store.string() + "' '" +
                                   (dir / ("h" + std::to_string(s) + ".ply")).string() + "' --age-months 4 --sex F");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  write_mesh(turned(head(4, 136.0), 30.0, Eigen::Vector3d(0.3, 1.0, 0.2)), dir / "off.ply");
  const std::string before = read_file(store / "catalog.sqlite");
  const RunResult r =
      run_cranio("atlas add '" + store.string() + "' '" + (dir / "off.ply").string() + "' --age-months 4 --sex F");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("did not land on the atlas mean"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("turned by"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(read_file(store / "catalog.sqlite"), before) << "a refused member changed the catalog";
  const RunResult list = run_cranio("atlas list '" + store.string() + "' --json '" + (dir / "l.json").string() + "'");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir / "l.json"))["bins"][0]["members"], 3);
}

}  // namespace cranio::test
