// Registration test and benchmark cases with exact ground truth.
#pragma once

#include <cranio/core.h>
#include <cranio/registration.h>
#include <cranio/surface.h>
#include <cranio/synth.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

namespace cranio::test {

// Midpoint subdivision: every edge gains its midpoint and every triangle
// becomes four. The old vertices keep their rows and positions, so a
// subdivided copy holds the original's vertices exactly (the true targets).
inline Mesh subdivide_midpoint(const Mesh& m) {
  std::map<std::pair<int, int>, int> mid;
  std::vector<Eigen::RowVector3d> added;
  const int n = static_cast<int>(m.V.rows());
  auto midpoint = [&](int a, int b) {
    const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
    const auto [it, inserted] = mid.try_emplace(key, n + static_cast<int>(added.size()));
    if (inserted) added.push_back(0.5 * (m.V.row(a) + m.V.row(b)));
    return it->second;
  };
  Mesh out;
  out.F.resize(4 * m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const int a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << ab, b, bc;
    out.F.row(4 * f + 2) << ca, bc, c;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(n + static_cast<Eigen::Index>(added.size()), 3);
  out.V.topRows(n) = m.V;
  for (std::size_t i = 0; i < added.size(); ++i) out.V.row(n + static_cast<Eigen::Index>(i)) = added[i];
  return out;
}

// A generated head with a face, noise 0.3 mm, in sizes and egg shapes that
// grow with `seed` (the automatic frame's scans; its reference is seed 1's
// defaults).
// The mesh turned by deg about `axis` through its vertices' centroid.
inline Mesh turned(const Mesh& m, double deg, const Eigen::Vector3d& axis) {
  Similarity T;
  const Eigen::Vector3d c = m.V.colwise().mean().transpose();
  T.R = Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, axis.normalized()).toRotationMatrix();
  T.t = c - T.R * c;
  return transformed(m, T);
}

inline HeadOptions face_head(int seed) {
  HeadOptions o;
  o.face = true;
  o.vertices = 12000;
  o.seed = seed;
  o.length_mm = 128.0 + 4.0 * seed;
  o.width_mm = 104.0 + 3.0 * seed;
  o.height_mm = 110.0 + 2.0 * seed;
  o.egg = 0.05 + 0.01 * seed;
  o.noise_mm = 0.3;
  return o;
}

// Angle of R_est^T R_true in degrees.
inline double rotation_error_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) * 180.0 / std::numbers::pi;
}

// Six Gaussian bumps of width 30-50 mm and alternating sign at random points
// of P: a smooth scalar field on the surface, peak near 1.
inline Eigen::VectorXd bump_amplitude(const MatrixX3d& P, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Eigen::Index> pick(0, P.rows() - 1);
  Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(P.rows());
  for (int b = 0; b < 6; ++b) {
    const Eigen::RowVector3d centre = P.row(pick(rng));
    const double width = 30.0 + 10.0 * (b % 3), sign = (b % 2) ? 1.0 : -1.0;
    for (Eigen::Index i = 0; i < P.rows(); ++i)
      amplitude(i) += sign * std::exp(-(P.row(i) - centre).squaredNorm() / (2 * width * width));
  }
  return amplitude;
}

// A smooth displacement field, like growth or a bulge: the bumps push the
// surface in or out along the direction from the centroid, scaled so that
// the largest displacement is `max_mm`. It carries a net rotation, which no
// surface registration can tell from the pose (docs/registration.md).
inline MatrixX3d smooth_displacement(const MatrixX3d& P, double max_mm, std::uint64_t seed) {
  const Eigen::VectorXd amplitude = bump_amplitude(P, seed);
  const Eigen::RowVector3d c = P.colwise().mean();
  MatrixX3d D(P.rows(), 3);
  for (Eigen::Index i = 0; i < P.rows(); ++i) D.row(i) = amplitude(i) * (P.row(i) - c).normalized();
  return D * (max_mm / D.rowwise().norm().maxCoeff());
}

// The same bumps along the surface normals (#P x 3, unit), made free of any
// similarity: the part of the normal field a n that a translation, rotation
// or scaling of P would produce (a n . n = n, (y x n), y . n) is projected
// out by least squares. What is left is pure shape change with a defined
// true position for every point; the similarity part belongs to the pose
// (docs/registration.md). Largest displacement `max_mm`.
inline MatrixX3d similarity_free_bumps(const MatrixX3d& P, const MatrixX3d& normals, double max_mm,
                                       std::uint64_t seed) {
  Eigen::VectorXd a = bump_amplitude(P, seed);
  const Eigen::RowVector3d c = P.colwise().mean();
  Eigen::MatrixXd B(P.rows(), 7);
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::RowVector3d y = P.row(i) - c, n = normals.row(i);
    B.block<1, 3>(i, 0) = n;
    B.block<1, 3>(i, 3) = y.cross(n);
    B(i, 6) = y.dot(n);
  }
  a -= B * (B.transpose() * B).ldlt().solve(B.transpose() * a);
  const MatrixX3d D = normals.array().colwise() * a.array();
  return D * (max_mm / D.rowwise().norm().maxCoeff());
}

// A mesh deformed by similarity_free_bumps and seen in a random pose (up to
// 30 degrees, 20 mm, scale 0.9-1.1): fixed row i is the true position of
// moving row i.
struct DeformedCase {
  MatrixX3d moving, fixed;
  Similarity pose;
};
inline DeformedCase deformed_case(const Mesh& mesh, double max_mm, std::uint64_t seed) {
  FeatureOptions f;
  f.area_weighted_normals = true;
  f.curvature = CurvatureMethod::OneRing;
  const MatrixX3d normals = compute_features(mesh, f).vertex_normals;
  const Similarity pose = random_similarity({30.0, 20.0, 0.9, 1.1}, seed);
  const MatrixX3d deformed = mesh.V + similarity_free_bumps(mesh.V, normals, max_mm, seed);
  return {mesh.V, pose.apply(deformed), pose};
}
inline double true_position_error(const MatrixX3d& moved, const DeformedCase& c) {
  return (moved - c.fixed).rowwise().norm().mean();
}

struct PoseError {
  double rotation_deg, translation_mm, scale_rel;
};

// Translation error is measured at the moving set's centroid, where it does
// not mix with the rotation error.
inline PoseError pose_error(const RegistrationResult& r, const Similarity& truth, const MatrixX3d& moving) {
  const Eigen::Vector3d c = moving.colwise().mean();
  const Eigen::Vector3d est = r.transform.topLeftCorner<3, 3>() * c + r.transform.topRightCorner<3, 1>();
  return {rotation_error_deg(r.similarity.R, truth.R), (est - truth.apply(c)).norm(),
          std::abs(r.similarity.scale / truth.scale - 1.0)};
}

// The rows of `fixed` (a transformed copy of `moving`) left after removing
// the `fraction` of points furthest along the face direction (anterior, -y
// in the moving set's LPS axes).
inline MatrixX3d crop_face(const MatrixX3d& moving, const MatrixX3d& fixed, double fraction) {
  const Eigen::VectorXd along = -(moving.col(1));
  std::vector<Eigen::Index> order(static_cast<std::size_t>(moving.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return along(a) < along(b); });
  const auto keep = static_cast<Eigen::Index>((1.0 - fraction) * static_cast<double>(moving.rows()));
  MatrixX3d cropped(keep, 3);
  for (Eigen::Index i = 0; i < keep; ++i) cropped.row(i) = fixed.row(order[static_cast<std::size_t>(i)]);
  return cropped;
}

}  // namespace cranio::test
