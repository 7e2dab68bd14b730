// CPD against exactly known transforms.
#include <gtest/gtest.h>

#include <cranio/core/kd_tree.h>
#include <cranio/core/parallel_for.h>
#include <cranio/io.h>
#include <cranio/registration.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <set>

#include "models.h"
#include "mstep.h"
#include "point_normals.h"
#include "radius_grid.h"
#include "registration_cases.h"
#include "test_support.h"

namespace cranio::test {
namespace {

enum class Condition { Clean, Noise, Outliers, Cropped };

MatrixX3d make_fixed(const MatrixX3d& moving, const Similarity& T, Condition c, std::uint64_t seed) {
  MatrixX3d fixed = T.apply(moving);
  std::mt19937_64 rng(seed);
  if (c == Condition::Noise) {
    std::normal_distribution<double> n(0.0, 1.0);
    for (Eigen::Index i = 0; i < fixed.rows(); ++i)
      for (int k = 0; k < 3; ++k) fixed(i, k) += n(rng);
  } else if (c == Condition::Outliers) {
    const Eigen::Index extra = fixed.rows() / 5;
    const Eigen::RowVector3d lo = fixed.colwise().minCoeff(), hi = fixed.colwise().maxCoeff();
    std::uniform_real_distribution<double> u(0.0, 1.0);
    fixed.conservativeResize(fixed.rows() + extra, 3);
    for (Eigen::Index i = fixed.rows() - extra; i < fixed.rows(); ++i)
      for (int k = 0; k < 3; ++k) fixed(i, k) = lo[k] + u(rng) * (hi[k] - lo[k]);
  } else if (c == Condition::Cropped) {
    fixed = crop_face(moving, fixed, 0.3);
  }
  return fixed;
}

void check_poses(const MatrixX3d& moving, Condition c, double max_rot_deg) {
  const double size = (moving.colwise().maxCoeff() - moving.colwise().minCoeff()).norm();
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const Similarity T = random_similarity({45.0, 0.3 * size, 0.8, 1.25}, seed);
    const MatrixX3d fixed = make_fixed(moving, T, c, seed);
    CpdOptions o;
    const RegistrationResult r = register_cpd(moving, fixed, o);
    const PoseError e = pose_error(r, T, moving);
    EXPECT_LE(e.rotation_deg, max_rot_deg) << "seed " << seed;
    EXPECT_LE(e.translation_mm, 0.5) << "seed " << seed;
    EXPECT_LE(e.scale_rel, 0.005) << "seed " << seed;
  }
}

MatrixX3d head_points(int n) {
  HeadOptions o;
  o.vertices = n;
  o.open_base = true;
  return infant_head(o).mesh.V;
}

// linear_points: the rigid fit on seeded subsets of 6000 points per set,
// applied to every moving point, lands where the fit on all points does
// (much smaller subsets do not: 2000 of these points ended 2.7 degrees off,
// 4000 0.55; compare refines on the whole surface after its 20000)
// (8k against a differently sampled 9k copy under a known pose, noise
// 0.3 mm).
TEST(Registration, ALinearFitOnSubsetsLandsWhereTheFullFitDoes) {
  const MatrixX3d moving = head_points(8000);
  const double size = (moving.colwise().maxCoeff() - moving.colwise().minCoeff()).norm();
  const Similarity T = random_similarity({40.0, 0.2 * size, 0.9, 1.1}, 7);
  MatrixX3d fixed = T.apply(head_points(9000));
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (Eigen::Index i = 0; i < fixed.size(); ++i) fixed.data()[i] += noise(rng);
  CpdOptions o;
  const RegistrationResult full = register_cpd(moving, fixed, o);
  o.linear_points = 6000;
  const RegistrationResult sub = register_cpd(moving, fixed, o);
  const PoseError ef = pose_error(full, T, moving), es = pose_error(sub, T, moving);
  std::printf("full: %.4f deg, %.4f mm, scale %.5f; subsets of 6000: %.4f deg, %.4f mm, scale %.5f\n", ef.rotation_deg,
              ef.translation_mm, ef.scale_rel, es.rotation_deg, es.translation_mm, es.scale_rel);
  ASSERT_EQ(sub.moved.rows(), moving.rows());
  EXPECT_LE((sub.moved - sub.similarity.apply(moving)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE(es.rotation_deg, 0.3);
  EXPECT_LE(es.translation_mm, 0.5);
  EXPECT_LE(es.scale_rel, 0.005);
  EXPECT_LE(rotation_error_deg(sub.similarity.R, full.similarity.R), 0.3);
}

TEST(Registration, RigidCleanHeadTenPoses) {
  check_poses(head_points(4000), Condition::Clean, 0.05);
}
TEST(Registration, RigidNoisyHeadTenPoses) {
  check_poses(head_points(4000), Condition::Noise, 0.5);
}
TEST(Registration, RigidOutliersHeadTenPoses) {
  check_poses(head_points(4000), Condition::Outliers, 0.5);
}
// With the face cropped, the rest of the generated head is near-round in the
// sagittal plane: over-relaxed EM found wrong basins (20-74 degrees) for 3
// poses, and a floor released at once let 7 lock 3.7 degrees off, one step
// of the near-regular vertex lattice (SQUAREM and anneal_steps, see
// docs/registration.md).
TEST(Registration, RigidCroppedHeadTenPoses) {
  check_poses(head_points(4000), Condition::Cropped, 0.5);
}

// The one cropped-head pose of 40 that a single start loses (seed 18 of
// cpd_rigid_cropped_head_40_poses, 74.8 degrees off): 7 coarse-level starts
// recover it, and the result names the winning start.
TEST(Registration, StartsRecoverTheCroppedHeadsWrongBasin) {
  const MatrixX3d moving = head_points(4000);
  const double size = (moving.colwise().maxCoeff() - moving.colwise().minCoeff()).norm();
  const Similarity T = random_similarity({45.0, 0.3 * size, 0.8, 1.25}, 18);
  const MatrixX3d fixed = crop_face(moving, T.apply(moving), 0.3);
  CpdOptions o;
  EXPECT_GT(pose_error(register_cpd(moving, fixed, o), T, moving).rotation_deg, 10.0);
  o.starts = 7;
  const RegistrationResult r = register_cpd(moving, fixed, o);
  const PoseError e = pose_error(r, T, moving);
  EXPECT_LE(e.rotation_deg, 0.5);
  EXPECT_LE(e.translation_mm, 0.5);
  EXPECT_LE(e.scale_rel, 0.005);
  ASSERT_FALSE(r.levels.empty());
  EXPECT_NE(r.levels.front().stop_reason.find("of 7"), std::string::npos) << r.levels.front().stop_reason;
  o.starts = 8;
  EXPECT_THROW(register_cpd(moving, fixed, o), InputError);
}

// Read once: the template tests use it a dozen times.
const Mesh& template_mesh() {
  static const Mesh mesh = read_mesh(shared_data() / "infant-template" / "CutExternalHeadSurface.vtp");
  return mesh;
}
MatrixX3d template_points() {
  return template_mesh().V;
}
TEST(Registration, RigidCleanTemplateTenPoses) {
  if (!has_shared_data()) GTEST_SKIP();
  check_poses(template_points(), Condition::Clean, 0.05);
}
TEST(Registration, RigidNoisyTemplateTenPoses) {
  if (!has_shared_data()) GTEST_SKIP();
  check_poses(template_points(), Condition::Noise, 0.5);
}
TEST(Registration, RigidOutliersTemplateTenPoses) {
  if (!has_shared_data()) GTEST_SKIP();
  check_poses(template_points(), Condition::Outliers, 0.5);
}
TEST(Registration, RigidCroppedTemplateTenPoses) {
  if (!has_shared_data()) GTEST_SKIP();
  check_poses(template_points(), Condition::Cropped, 0.5);
}

TEST(Registration, CorrespondenceOnRigidCopy) {
  HeadOptions o;
  o.vertices = 4000;
  const Mesh head = infant_head(o).mesh;
  const Similarity T = random_similarity({30.0, 20.0, 0.9, 1.1}, 7);
  const RegistrationResult r = register_cpd(head.V, T.apply(head.V));
  // Vertex adjacency to accept a direct neighbour of the true match.
  std::vector<std::vector<int>> nbr(static_cast<std::size_t>(head.V.rows()));
  for (Eigen::Index f = 0; f < head.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) nbr[static_cast<std::size_t>(head.F(f, k))].push_back(head.F(f, (k + 1) % 3));
  Eigen::Index good = 0;
  for (Eigen::Index n = 0; n < head.V.rows(); ++n) {
    const int m = r.correspondence(n);
    const auto& nb = nbr[static_cast<std::size_t>(n)];
    if (m == n || std::find(nb.begin(), nb.end(), m) != nb.end()) ++good;
  }
  EXPECT_GE(static_cast<double>(good), 0.99 * static_cast<double>(head.V.rows()));
  EXPECT_LT(r.match_distance.maxCoeff(), 1e-3);
  EXPECT_TRUE(r.converged);
}

// Moving and fixed sampled differently (7.8k and 9.0k vertices of one
// head): with sigma released below the spacing the pose locked onto the
// samplings' lattices, 1.03 mm RMS from the true positions; the kept
// annealing floor ends at 0.13 mm. Released by hand, the same case is
// worse, so the test also shows what the option does.
TEST(Registration, DifferentSamplingsKeepTheFloorAndLandOnTheTruth) {
  HeadOptions o;
  o.seed = 11;
  o.vertices = 8000;
  const Mesh moving = infant_head(o).mesh;
  o.vertices = 8800;
  const Similarity T = random_similarity({40.0, 30.0, 0.85, 1.2}, 3);
  const MatrixX3d fixed = T.apply(infant_head(o).mesh.V);
  const auto rms_to_truth = [&](const RegistrationResult& r) {
    return std::sqrt((r.moved - T.apply(moving.V)).rowwise().squaredNorm().mean());
  };
  const double kept = rms_to_truth(register_cpd(moving.V, fixed));
  CpdOptions released;
  released.anneal.keep = false;
  const double free = rms_to_truth(register_cpd(moving.V, fixed, released));
  std::printf("different samplings: %.3f mm RMS to the truth with the floor kept, %.3f mm released\n", kept, free);
  EXPECT_LT(kept, 0.3);
  EXPECT_GT(free, 2.0 * kept);
}

// The truncated E-step's grid search finds exactly the points within the
// radius, for radii from below the point spacing to the whole set, and for
// queries inside, beside and far outside the points.
TEST(Registration, RadiusGridFindsExactlyThePointsWithinTheRadius) {
  HeadOptions o;
  o.vertices = 3000;
  const MatrixX3d P = infant_head(o).mesh.V;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-150.0, 150.0);
  for (double radius : {0.5, 4.0, 20.0, 400.0}) {
    const reg::RadiusGrid grid(P, radius);
    for (int q = 0; q < 200; ++q) {
      const Eigen::RowVector3d x =
          q < 100 ? Eigen::RowVector3d(P.row(q * 17)) : Eigen::RowVector3d(u(rng), u(rng), u(rng));
      std::set<unsigned> want, got;
      for (Eigen::Index i = 0; i < P.rows(); ++i)
        if ((P.row(i) - x).squaredNorm() <= radius * radius) want.insert(static_cast<unsigned>(i));
      grid.for_each(x.data(), [&](unsigned i, double d2) {
        EXPECT_NEAR(d2, (P.row(i) - x).squaredNorm(), 1e-9);
        got.insert(i);
      });
      ASSERT_EQ(got, want) << "radius " << radius << " query " << q;
    }
  }
  // A flat set (z = 0) with a tiny radius: the cell cap widens the cells,
  // and the query stays exact.
  MatrixX3d flat = P;
  flat.col(2).setZero();
  const reg::RadiusGrid flat_grid(flat, 1e-6);
  for (Eigen::Index q = 0; q < flat.rows(); q += 97) {
    std::set<unsigned> want, got;
    for (Eigen::Index i = 0; i < flat.rows(); ++i)
      if ((flat.row(i) - flat.row(q)).squaredNorm() <= 1e-12) want.insert(static_cast<unsigned>(i));
    flat_grid.for_each(flat.row(q).data(), [&](unsigned i, double) { got.insert(i); });
    ASSERT_EQ(got, want) << "flat query " << q;
  }
  const double far[3] = {1e6, -1e6, 3e5};
  int found = 0;
  reg::RadiusGrid(P, 4.0).for_each(far, [&](unsigned, double) { ++found; });
  EXPECT_EQ(found, 0);
}

// Two noisy 1.5k-point heads of other seeds (so that sigma stays finite),
// the second moved by T.
struct NoisyPair {
  MatrixX3d moving, fixed;
  Similarity T;
};
NoisyPair noisy_pair() {
  HeadOptions o;
  o.vertices = 1500;
  o.noise_mm = 0.5;
  NoisyPair p;
  p.moving = infant_head(o).mesh.V;
  o.seed = 2;
  p.T = random_similarity({20.0, 10.0, 0.95, 1.05}, 4);
  p.fixed = p.T.apply(infant_head(o).mesh.V);
  return p;
}

TEST(Registration, AcceleratedMatchesExactDenseEStep) {
  // The coarse-to-fine, KD-tree-truncated run against the exact dense E-step
  // on the full sets.
  const auto [moving, fixed, T] = noisy_pair();
  CpdOptions fast;
  fast.acceleration.coarse_points = 400;  // two levels, the finest one truncated
  CpdOptions exact;
  exact.acceleration.enabled = false;
  const RegistrationResult a = register_cpd(moving, fixed, fast), b = register_cpd(moving, fixed, exact);
  ASSERT_TRUE(a.converged && b.converged) << a.stop_reason << " / " << b.stop_reason;
  const double rel = (a.transform - b.transform).norm() / b.transform.norm();
  EXPECT_LE(rel, 1e-4);
  EXPECT_LE(rotation_error_deg(a.similarity.R, T.R), 0.5);
  EXPECT_LE(rotation_error_deg(b.similarity.R, T.R), 0.5) << b.iterations << " " << b.stop_reason;
}

// CPD inside another parallel loop (the automatic frame runs its starts so):
// its own regions then get one thread, and every per-thread slot they did
// not fill must stay out of the sums. Before, the dense E-step crashed on
// an empty slot and the nonrigid Gram matrix summed half its rows.
TEST(Registration, InsideAParallelLoopGivesTheSameResult) {
  const NoisyPair p = noisy_pair();  // no structured binding: clang 14 cannot capture one
  std::vector<CpdOptions> runs(3);
  runs[0].acceleration.enabled = false;      // dense E-step
  runs[1].acceleration.coarse_points = 400;  // truncated E-step on the finest level
  runs[2].mode = CpdMode::Nonrigid;
  runs[2].nonrigid.control_points = 100;
  std::vector<RegistrationResult> inside(runs.size());
  parallel_for(runs.size(), [&](std::size_t i) { inside[i] = register_cpd(p.moving, p.fixed, runs[i]); });
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RegistrationResult outside = register_cpd(p.moving, p.fixed, runs[i]);
    // Sums split over other threads: equal to rounding, not to the bit.
    EXPECT_LE((inside[i].moved - outside.moved).cwiseAbs().maxCoeff(), 1e-4) << "run " << i;
    EXPECT_EQ(inside[i].converged, outside.converged) << "run " << i;
  }
}

// The nonrigid model's sums against their definitions on a head's points:
// the sliding penalty's matrix (built from six weighted Gram matrices) gives
// sum_m |(I - n n^T) (G C)_m|^2, and an over-relaxed T(Y) formed from two
// remembered ones equals Y + G C computed afresh.
TEST(Registration, NonrigidSumsMatchTheirDefinitions) {
  HeadOptions o;
  o.vertices = 2000;
  const MatrixX3d Y = infant_head(o).mesh.V / 80.0;  // about unit radius, as CPD normalises
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  MatrixX3d ctrl(25, 3);
  for (Eigen::Index k = 0; k < ctrl.rows(); ++k) ctrl.row(k) = Y.row(k * 79);
  reg::NonrigidModel model;
  model.G = reg::gaussian_kernel(Y, ctrl, 1.0);
  const MatrixX3d N = reg::point_normals(Y);
  reg::set_tangent(model, N);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::MatrixX3d C(ctrl.rows(), 3);
    for (Eigen::Index i = 0; i < C.size(); ++i) C.data()[i] = n(rng);
    const Eigen::MatrixX3d V = model.G * C;
    double want = 0.0;
    for (Eigen::Index m = 0; m < Y.rows(); ++m) {
      const Eigen::Vector3d nm = N.row(m).transpose(), v = V.row(m).transpose();
      want += (v - nm * nm.dot(v)).squaredNorm();
    }
    EXPECT_NEAR(reg::tangential_energy(model, C), want, 1e-10 * want) << "trial " << trial;
  }
  // Over-relaxation: C0 + eta (C1 - C0) from two applied fields.
  reg::NonrigidField field;
  field.set_kernel(model.G, reg::gaussian_kernel(ctrl, ctrl, 1.0));
  Eigen::MatrixX3d C0(ctrl.rows(), 3), C1(ctrl.rows(), 3);
  for (Eigen::Index i = 0; i < C0.size(); ++i) {
    C0.data()[i] = 0.1 * n(rng);
    C1.data()[i] = 0.1 * n(rng);
  }
  field.C = C0;
  (void)field.apply(Y);
  field.C = C1;
  (void)field.apply(Y);
  field.extrapolate(Eigen::Map<const Eigen::VectorXd>(C0.data(), C0.size()), 2.25);
  const Eigen::MatrixX3d Cr = C0 + 2.25 * (C1 - C0);
  EXPECT_LE((field.C - Cr).cwiseAbs().maxCoeff(), 1e-15);
  const MatrixX3d fresh = Y + model.G * Cr;
  EXPECT_LE((field.apply(Y) - fresh).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Registration, AffineRecoversKnownAffineMap) {
  const MatrixX3d moving = head_points(3000);
  Eigen::Matrix3d B;
  B << 1.1, 0.05, 0.0, -0.04, 0.92, 0.03, 0.02, 0.0, 1.05;
  const Eigen::Vector3d t(5.0, -3.0, 8.0);
  const MatrixX3d fixed = (moving * B.transpose()).rowwise() + t.transpose();
  CpdOptions o;
  o.mode = CpdMode::Affine;
  const RegistrationResult r = register_cpd(moving, fixed, o);
  EXPECT_LT((r.transform.topLeftCorner<3, 3>() - B).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT((r.transform.topRightCorner<3, 1>() - t).norm(), 1e-2);
  EXPECT_LT(r.rms, 1e-3);
}

// A known smooth deformation of the infant template (bumps
// of up to 8 mm along the normals, free of any similarity) seen in a random
// pose. Measured at the true displaced position of every point, not as a
// surface distance, which hides sliding.
DeformedCase deformed_template(std::uint64_t seed) {
  return deformed_case(template_mesh(), 8.0, seed);
}

TEST(Registration, NonrigidRecoversTrueTemplatePositions) {
  if (!has_shared_data()) GTEST_SKIP();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const DeformedCase c = deformed_template(seed);
    CpdOptions nonrigid;
    nonrigid.mode = CpdMode::Nonrigid;
    const double e_nonrigid = true_position_error(register_cpd(c.moving, c.fixed, nonrigid).moved, c);
    const double e_rigid = true_position_error(register_cpd(c.moving, c.fixed).moved, c);
    EXPECT_LE(e_nonrigid, 1.0) << "seed " << seed;
    EXPECT_GE(e_rigid, 1.5) << "seed " << seed;
    EXPECT_GE(e_rigid, 2.0 * e_nonrigid) << "seed " << seed;
  }
}

TEST(Registration, MyronenkoFieldSlidesAlongTheVault) {
  // Why the default nonrigid model differs from Myronenko's: with beta 2,
  // lambda 3, an unconstrained field and no sliding cost (the thesis
  // preset's nonrigid model),
  // the same case fits the surface but its points slide by millimetres.
  if (!has_shared_data()) GTEST_SKIP();
  const DeformedCase c = deformed_template(1);
  CpdOptions o;
  o.mode = CpdMode::Nonrigid;
  o.nonrigid.beta = 2.0;
  o.nonrigid.lambda = 3.0;
  o.nonrigid.similarity_free_deformation = false;
  o.nonrigid.sliding_penalty = 0.0;
  const RegistrationResult r = register_cpd(c.moving, c.fixed, o);
  EXPECT_LT(r.rms, 1.0);
  EXPECT_GT(true_position_error(r.moved, c), 2.0);
}

TEST(Registration, BumpedTemplateFitsBetterRotated) {
  // Why the nonrigid 1 mm target on true positions is out of reach (see
  // docs/registration.md): on the near-round vault, a rigid fit of a copy
  // with radial bumps (zero rotation by construction) is rotated by several
  // degrees, and fits the surface better there than at the true pose. The
  // likelihood itself prefers the wrong pose.
  if (!has_shared_data()) GTEST_SKIP();
  const MatrixX3d moving = template_points();
  const MatrixX3d bumped = moving + smooth_displacement(moving, 8.0, 6);
  const RegistrationResult r = register_cpd(moving, bumped);
  const KdTree tree(moving);
  double s2 = 0.0;
  for (Eigen::Index i = 0; i < bumped.rows(); ++i) s2 += tree.nearest(bumped.row(i).data()).second;
  const double rms_true_pose = std::sqrt(s2 / static_cast<double>(bumped.rows()));
  EXPECT_GT(rotation_error_deg(r.similarity.R, Eigen::Matrix3d::Identity()), 3.0);
  EXPECT_LT(r.rms, 0.9 * rms_true_pose);
}

TEST(Registration, PosteriorPointsLieOnTheMovedSurface) {
  // Clean rigid copy: the posterior-weighted partner of each fixed point is
  // the fixed point itself (to well below the point spacing).
  const MatrixX3d moving = head_points(3000);
  const Similarity T = random_similarity({20.0, 10.0, 1.0, 1.0}, 5);
  CpdOptions o;
  o.posterior_points = true;
  const MatrixX3d fixed = T.apply(moving);
  const RegistrationResult r = register_cpd(moving, fixed, o);
  ASSERT_EQ(r.posterior_points.rows(), fixed.rows());
  EXPECT_LT((r.posterior_points - fixed).rowwise().norm().maxCoeff(), 1e-3);
}

TEST(Registration, NonConvergenceIsAResultNotAnError) {
  const MatrixX3d moving = head_points(2000);
  const Similarity T = random_similarity({30.0, 20.0, 1.0, 1.0}, 9);
  CpdOptions o;
  o.max_iterations = 2;
  const RegistrationResult r = register_cpd(moving, T.apply(moving), o);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.stop_reason, "max_iterations reached");
  EXPECT_EQ(r.correspondence.size(), moving.rows());
}

TEST(Registration, ALargeRegistrationWritesNothingToStderr) {
  // Libraries never print: an 80k-point fit (past every size-dependent
  // branch of the M-step) leaves stderr empty.
  const MatrixX3d moving = head_points(80000);
  const Similarity T = random_similarity({10.0, 5.0, 1.0, 1.0}, 3);
  CpdOptions o;
  o.max_iterations = 5;
  testing::internal::CaptureStderr();
  const RegistrationResult r = register_cpd(moving, T.apply(moving), o);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.moved.rows(), moving.rows());
  EXPECT_EQ(err, "");
}

TEST(Registration, BadInputThrowsInputError) {
  const MatrixX3d good = head_points(2000);
  EXPECT_THROW(register_cpd(MatrixX3d(0, 3), good), InputError);
  EXPECT_THROW(register_cpd(good.topRows(3), good), InputError);
  MatrixX3d nan = good;
  nan(10, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(register_cpd(good, nan), InputError);
  const MatrixX3d same = MatrixX3d::Constant(100, 3, 4.0);
  EXPECT_THROW(register_cpd(same, good), InputError);
  CpdOptions o;
  o.outlier_weight = 1.0;
  EXPECT_THROW(register_cpd(good, good, o), InputError);
}

}  // namespace
TEST(KdTree, NearestByRadiusAreTheKNearestInOrderFromAnyHint) {
  const Mesh head = infant_head(HeadOptions{}).mesh;
  const KdTree tree(head.V);
  std::vector<std::pair<unsigned, double>> found;
  std::vector<unsigned> idx(300);
  std::vector<double> d2(300);
  std::vector<std::pair<unsigned, double>> first;
  for (Eigen::Index v = 0; v < head.V.rows(); v += 131)
    for (double hint : {0.0, 1e-4, 30.0, 1e5}) {
      const double q[3] = {head.V(v, 0), head.V(v, 1), head.V(v, 2)};
      const double kth = tree.knn_by_radius(q, 300, hint, found);
      tree.knn(q, 300, idx.data(), d2.data());
      ASSERT_EQ(found.size(), 300u);
      EXPECT_EQ(kth, d2[299]);
      for (std::size_t i = 0; i < 300; ++i) EXPECT_EQ(found[i].second, d2[i]);  // closest first
      // The same points in the same order whatever the hint.
      if (hint == 0.0) first = found;
      EXPECT_EQ(found, first);
    }
  // A tree of fewer than k points gives them all, and the farthest.
  const MatrixX3d few = head.V.topRows(10);
  const KdTree small(few);
  const double q0[3] = {few(0, 0), few(0, 1), few(0, 2)};
  const double far = small.knn_by_radius(q0, 300, 0.0, found);
  ASSERT_EQ(found.size(), 10u);
  double farthest = 0.0;
  for (const auto& f : found) farthest = std::max(farthest, f.second);
  EXPECT_EQ(far, farthest);
}

}  // namespace cranio::test
