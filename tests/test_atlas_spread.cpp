// The atlas's per-vertex spread against a population whose spread is known:
// the std map within 15 % of the truth with Pearson
// r >= 0.85, and leave-one-out z-scores calibrated (3-8 % of vertices beyond
// |z| = 2, under 1 % beyond 3). Two populations: the head generator, and the
// bundled real infant template (an open cap).
#include <gtest/gtest.h>

#include <cranio/atlas.h>
#include <cranio/core.h>
#include <cranio/core/kd_tree.h>
#include <cranio/io.h>
#include <cranio/synth.h>

#include <Eigen/QR>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "test_support.h"

namespace cranio::test {
namespace {

constexpr int kMembers = 30;
constexpr int kVertices = 3000;     // the spread tests
constexpr int kLooVertices = 2000;  // leave-one-out builds 10 atlases: smaller heads

// Members = base + sum_k sigma_k c_ik phi_k n (c ~ N(0, 1)), each under a
// random similarity pose. phi_k: Gaussian bumps (0.55 rad wide) about the 12
// icosahedron directions from the centroid, so every part of the head varies;
// sigma_k from 1 to 3 mm, so the spread differs from place to place.
struct KnownPopulation {
  Mesh base;                  // LPS, unposed
  std::vector<Mesh> members;  // posed
  // Per base vertex, mm: the spread of the members' shape parts (below)
  // about their mean, n - 1 in the denominator. Pose and size are not shape:
  // a bump that a small tilt or shift of the whole head would produce is
  // absorbed by any alignment, so only the rest is known spread. (A fit with
  // the generator's correspondences, Umeyama, absorbs less and is not what a
  // surface alignment can see: on this population it gives 1.42 mm where
  // the shape part gives 1.1 mm.)
  Eigen::VectorXd known_std;
};

// The part of a normal offset field o (#V) that no similarity move of the
// surface can produce: o minus its least-squares projection on the seven
// normal-velocity fields of translation (n), rotation (x cross n) and scale
// (x . n), x about the centroid. This is what the best point-to-surface
// alignment leaves, to first order.
Eigen::VectorXd shape_part(const Mesh& base, const MatrixX3d& N, const Eigen::VectorXd& o) {
  const Eigen::RowVector3d c = base.V.colwise().mean();
  Eigen::MatrixXd B(base.V.rows(), 7);
  for (Eigen::Index j = 0; j < base.V.rows(); ++j) {
    const Eigen::Vector3d x = (base.V.row(j) - c).transpose(), n = N.row(j).transpose();
    B.row(j) << n.transpose(), x.cross(n).transpose(), x.dot(n);
  }
  return o - B * B.colPivHouseholderQr().solve(o);
}

Eigen::MatrixXd mode_fields(const Mesh& base) {
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  const double ico[12][3] = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                             {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  const double sigma[12] = {3.0, 1.0, 2.0, 1.5, 3.0, 2.5, 1.0, 2.0, 1.5, 3.0, 2.5, 1.0};
  const Eigen::RowVector3d c = base.V.colwise().mean();
  Eigen::MatrixXd A(base.V.rows(), 12);
  for (int k = 0; k < 12; ++k) {
    const Eigen::RowVector3d d = Eigen::RowVector3d(ico[k][0], ico[k][1], ico[k][2]).normalized();
    for (Eigen::Index j = 0; j < base.V.rows(); ++j) {
      const Eigen::RowVector3d u = (base.V.row(j) - c).normalized();
      A(j, k) = sigma[k] * std::exp(-(u - d).squaredNorm() / (2 * 0.55 * 0.55));
    }
  }
  return A;
}

KnownPopulation make_known_population(const Mesh& base, int n, std::uint64_t seed) {
  KnownPopulation p;
  p.base = base;
  const MatrixX3d N = compute_features(base).vertex_normals;
  const Eigen::MatrixXd A = mode_fields(base);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Index nv = base.V.rows();
  Eigen::MatrixXd offsets(nv, n);  // after the Umeyama fit, along the base normals
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd coef(A.cols());
    for (Eigen::Index k = 0; k < coef.size(); ++k) coef(k) = normal(rng);
    const Eigen::VectorXd amplitude = A * coef;
    Mesh h = base;
    for (Eigen::Index j = 0; j < nv; ++j) h.V.row(j) += amplitude(j) * N.row(j);
    offsets.col(i) = shape_part(base, N, amplitude);
    const Similarity pose = random_similarity({15.0, 20.0, 0.9, 1.1}, seed * 1000 + static_cast<std::uint64_t>(i));
    p.members.push_back(transformed(h, pose));
  }
  const Eigen::VectorXd mean = offsets.rowwise().mean();
  p.known_std = ((offsets.colwise() - mean).rowwise().squaredNorm() / (n - 1.0)).cwiseSqrt();
  return p;
}

AtlasOptions spread_options(int vertices = kVertices) {
  AtlasOptions o;
  o.template_decimation = decimated_to(vertices);
  o.member_decimation = decimated_to(vertices);
  // The populations are posed at random (up to 15 degrees each, 30 between
  // two members) for the registration to undo, not placed by a frame: the
  // quality gate's pose limit does not apply (its RMS and overlap do).
  o.quality.max_pose_deg = o.max_rotation_deg;
  return o;
}

// As the store does it: the merges, then the second pass from their poses.
Atlas build(const std::vector<const Mesh*>& members, const AtlasOptions& o) {
  Atlas a = start_atlas(*members.front(), o);
  std::vector<Mesh> all{*members.front()};
  std::vector<Similarity> poses{Similarity{}};
  for (std::size_t i = 1; i < members.size(); ++i) {
    poses.push_back(merge_into_atlas(a, *members[i], o).member_pose);
    all.push_back(*members[i]);
  }
  if (o.spread == AtlasSpread::SecondPass) measure_spread(a, all, poses, o);
  return a;
}

struct SpreadFit {
  double ratio = 0.0;  // mean atlas std / mean known std (matched vertices)
  double r = 0.0;      // per-vertex Pearson correlation
};

// Matches atlas vertices to base vertices through a similarity fit of the
// atlas mean onto the base; the atlas's std is rescaled by that fit's scale
// (the atlas has its members' mean size, not the base's).
SpreadFit compare_spread(const Atlas& atlas, const KnownPopulation& p) {
  const RegistrationResult rr = register_cpd(atlas.mesh.V, p.base.V);
  const KdTree tree(p.base.V);
  const Eigen::VectorXd sd = atlas.std_mm() * rr.similarity.scale;
  Eigen::VectorXd known(sd.size());
  for (Eigen::Index j = 0; j < sd.size(); ++j) {
    const Eigen::Vector3d q = rr.moved.row(j);
    known(j) = p.known_std(tree.nearest(q.data()).first);
  }
  SpreadFit f;
  const double ms = sd.mean(), mk = known.mean();
  f.ratio = ms / mk;
  f.r = ((sd.array() - ms) * (known.array() - mk)).sum() /
        std::sqrt((sd.array() - ms).square().sum() * (known.array() - mk).square().sum());
  return f;
}

Mesh generator_base(int vertices = kVertices) {
  HeadOptions o;
  o.vertices = vertices;
  return infant_head(o).clean;
}

std::optional<Mesh> template_base(int vertices = kVertices) {
  if (!has_shared_data()) return std::nullopt;  // the caller skips, with the reason
  // RAS on disk (+y anterior, see test_flatness_profiles.cpp): into LPS.
  Mesh t = read_mesh(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp");
  t.V.col(0) *= -1.0;
  t.V.col(1) *= -1.0;
  DecimationOptions d;
  d.target_vertices = vertices;
  return decimate_mesh(t, d);
}

std::vector<const Mesh*> all_but(const KnownPopulation& p, int left_out) {
  std::vector<const Mesh*> out;
  for (int i = 0; i < static_cast<int>(p.members.size()); ++i)
    if (i != left_out) out.push_back(&p.members[static_cast<std::size_t>(i)]);
  return out;
}

void expect_spread_recovered(const char* name, const Mesh& base) {
  const KnownPopulation p = make_known_population(base, kMembers, 7);
  AtlasOptions second = spread_options(), streaming = spread_options();
  streaming.spread = AtlasSpread::Streaming;
  const SpreadFit s2 = compare_spread(build(all_but(p, -1), second), p);
  const SpreadFit s1 = compare_spread(build(all_but(p, -1), streaming), p);
  std::printf("%s, %d members: known mean std %.2f mm; second pass std/known %.3f, r %.3f; streaming %.3f, r %.3f\n",
              name, kMembers, p.known_std.mean(), s2.ratio, s2.r, s1.ratio, s1.r);
  EXPECT_NEAR(s2.ratio, 1.0, 0.15) << name;
  EXPECT_GE(s2.r, 0.85) << name;
}

TEST(AtlasSpread, SecondPassRecoversAKnownSpreadOnTheGenerator) {
  expect_spread_recovered("head generator", generator_base());
}

TEST(AtlasSpread, SecondPassRecoversAKnownSpreadOnTheInfantTemplate) {
  const std::optional<Mesh> base = template_base();
  if (!base) GTEST_SKIP() << "../shared/data missing";
  expect_spread_recovered("infant template", *base);
}

// Leave-one-out: an atlas of 29 members, the left-out one measured as a
// patient is. Each fold builds an atlas (about 18 s), so the suite leaves
// out 6 members in turn; CRANIO_LOO_FOLDS=30 runs all of them.
int loo_folds() {
  const char* env = std::getenv("CRANIO_LOO_FOLDS");
  return env ? std::clamp(std::atoi(env), 1, kMembers) : 6;
}

void expect_calibrated(const char* name, const Mesh& base, int folds) {
  const KnownPopulation p = make_known_population(base, kMembers, 11);
  const AtlasOptions o = spread_options(kLooVertices);
  long long beyond2 = 0, beyond3 = 0, total = 0;
  for (int i = 0; i < folds; ++i) {
    const Atlas a = build(all_but(p, i), o);
    const Eigen::VectorXd z = measure_against_atlas(a, p.members[static_cast<std::size_t>(i)], o).z;
    beyond2 += (z.array().abs() > 2.0).count();
    beyond3 += (z.array().abs() > 3.0).count();
    total += z.size();
  }
  const double f2 = 100.0 * static_cast<double>(beyond2) / static_cast<double>(total);
  const double f3 = 100.0 * static_cast<double>(beyond3) / static_cast<double>(total);
  std::printf("%s, leave-one-out over %d members (atlases of %d): |z| > 2 on %.2f %%, |z| > 3 on %.2f %% of vertices\n",
              name, folds, kMembers - 1, f2, f3);
  EXPECT_GE(f2, 3.0) << name;
  EXPECT_LE(f2, 8.0) << name;
  EXPECT_LT(f3, 1.0) << name;
}

TEST(AtlasSpread, LeaveOneOutZScoresAreCalibratedOnTheGenerator) {
  expect_calibrated("head generator", generator_base(kLooVertices), loo_folds());
}

TEST(AtlasSpread, LeaveOneOutZScoresAreCalibratedOnTheInfantTemplate) {
  const std::optional<Mesh> base = template_base(kLooVertices);
  if (!base) GTEST_SKIP() << "../shared/data missing";
  expect_calibrated("infant template", *base, loo_folds());
}

// The refinement ends at the same pose from different starts, so a
// member's deviation map does not depend on its pose (CPD alone: +-10 %).
TEST(AtlasSpread, MeasurementDoesNotDependOnThePose) {
  const KnownPopulation p = make_known_population(generator_base(), 3, 5);
  const AtlasOptions o = spread_options();
  const Atlas a = start_atlas(p.members[0], o);
  const Mesh& m = p.members[1];
  const Eigen::VectorXd d0 = measure_against_atlas(a, m, o).signed_distance_mm;
  for (std::uint64_t seed : {21u, 22u, 23u}) {
    const Similarity pose = random_similarity({10.0, 10.0, 0.97, 1.03}, seed);
    const Eigen::VectorXd d = measure_against_atlas(a, transformed(m, pose), o).signed_distance_mm / pose.scale;
    const double rms = std::sqrt((d - d0).squaredNorm() / static_cast<double>(d.size()));
    const double size = std::sqrt(d0.squaredNorm() / static_cast<double>(d0.size()));
    std::printf("pose %llu: deviation maps differ by %.4f mm RMS (map RMS %.3f mm)\n",
                static_cast<unsigned long long>(seed), rms, size);
    EXPECT_LT(rms, 0.02 * size);
  }
}

// A refinement from a known small similarity move recovers it.
TEST(AtlasSpread, RefinementRecoversASmallSimilarity) {
  const Mesh target = generator_base();
  const Similarity pose = random_similarity({3.0, 3.0, 0.98, 1.02}, 9);
  const SurfaceRefineResult r = refine_onto_surface(pose.apply(target.V), target);
  EXPECT_TRUE(r.converged);
  EXPECT_LT((r.moved - target.V).rowwise().norm().maxCoeff(), 0.01);
  EXPECT_EQ(r.used, target.V.rows());
}

// Where a scan does not reach (an open cap against a closed atlas), the
// deviation is NaN, not a distance to the rim; summaries skip it. The cap
// keeps the removed vertices as isolated points, as scans often have them:
// they must not count as surface.
TEST(AtlasSpread, RegionsBeyondAnOpenRimAreNotMeasured) {
  const Mesh closed = generator_base();
  Atlas a = start_atlas(closed, spread_options());
  // The scan: the head without its lowest 30 % (z is superior in LPS).
  const double lo = closed.V.col(2).minCoeff(), hi = closed.V.col(2).maxCoeff();
  const double cut = lo + 0.3 * (hi - lo);
  std::vector<Eigen::Index> faces;
  for (Eigen::Index f = 0; f < closed.F.rows(); ++f)
    if (closed.V(closed.F(f, 0), 2) > cut && closed.V(closed.F(f, 1), 2) > cut && closed.V(closed.F(f, 2), 2) > cut)
      faces.push_back(f);
  Mesh cap = closed;
  cap.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t k = 0; k < faces.size(); ++k) cap.F.row(static_cast<Eigen::Index>(k)) = closed.F.row(faces[k]);
  const AtlasDeviation d = atlas_deviation(a, cap, spread_options());
  // Margins of two edge lengths (about 4 mm here) either side of the cut.
  Eigen::Index below = 0, wrong = 0;
  for (Eigen::Index j = 0; j < closed.V.rows(); ++j) {
    const double z = closed.V(j, 2);
    if (z < cut - 8.0) {
      ++below;
      wrong += std::isnan(d.signed_distance_mm(j)) ? 0 : 1;
    } else if (z > cut + 8.0) {
      wrong += std::isnan(d.signed_distance_mm(j)) || std::abs(d.signed_distance_mm(j)) > 1e-6 ? 1 : 0;
    }
  }
  std::printf("%lld of %lld atlas vertices not covered by the cap; %lld misjudged\n",
              static_cast<long long>(d.uncovered), static_cast<long long>(closed.V.rows()),
              static_cast<long long>(wrong));
  EXPECT_GT(below, 100);
  EXPECT_EQ(wrong, 0);
  const CoveredRange r = covered_range(d.signed_distance_mm);
  EXPECT_EQ(r.count, closed.V.rows() - d.uncovered);
  EXPECT_LT(std::abs(r.max), 1e-6);
}

// The store records which spread each revision holds, hands it back with
// the atlas, and keeps it through a rebuild.
TEST(AtlasSpread, StoreRecordsTheStatisticOfEachRevision) {
  const KnownPopulation p = make_known_population(generator_base(), 3, 3);
  for (const AtlasSpread spread : {AtlasSpread::SecondPass, AtlasSpread::Streaming}) {
    ScratchDir dir;
    const std::string store = (dir / "store").string();
    AtlasOptions o = spread_options();
    o.spread = spread;
    init_store(store, o);
    for (int i = 0; i < 3; ++i) {
      AddRequest r;
      r.content_hash = "scan-" + std::to_string(i);
      r.age_months = 4;
      r.sex = "F";
      add_to_store(store, p.members[static_cast<std::size_t>(i)], r, o);
    }
    const std::string name = spread_name(spread);
    EXPECT_EQ(list_store(store).front().statistic, name);
    const Atlas a = load_atlas(store, "F_3-6m");
    EXPECT_EQ(a.statistic, spread);
    if (spread == AtlasSpread::SecondPass) {
      // What was stored is what the z-scores divide by, and every member counted.
      EXPECT_EQ(a.spread_count.minCoeff(), 3.0);
      EXPECT_GT(a.std_mm().mean(), 0.0);
    }
    EXPECT_LE(rebuild_bin(store, "F_3-6m", o), 1e-6);
    EXPECT_EQ(show_bin(store, "F_3-6m").statistic, name);
    EXPECT_TRUE(check_store(store).consistent);
  }
}

}  // namespace
}  // namespace cranio::test
