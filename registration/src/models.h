// Private: the CPD transform models, their parameters and the adapters
// the EM driver runs (em_driver.h): apply(Y), mstep(e, X, Y, sigma2),
// penalty(sigma2) (the regulariser added to the negative log-likelihood)
// and the parameters as one vector (params / set_params, which projects
// back onto the model's family). All in normalised coordinates.
#pragma once

#include <array>
#include <cstdint>

#include <cranio/core/mesh.h>

#include "estep.h"

namespace cranio::reg {

struct RigidParams {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;
  [[nodiscard]] MatrixX3d apply(const MatrixX3d& Y) const;
};

struct AffineParams {
  Eigen::Matrix3d B = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  [[nodiscard]] MatrixX3d apply(const MatrixX3d& Y) const;
};

// Low-rank nonrigid model: T(Y) = Y + G C with G (M x K) the Gaussian kernel
// between the points and K control points, C (K x 3) the coefficients.
struct NonrigidModel {
  Eigen::MatrixXd G;    // M x K
  Eigen::MatrixXd Gkk;  // K x K, kernel among control points (the RKHS norm)
  // Similarity-free field: with held_moments = 6 the displacements G C of
  // the M points have zero sum and zero moment (no net translation or
  // rotation); with 7 also no net radial part (scale). 0 = free field.
  int held_moments = 0;
  Eigen::MatrixXd moments;  // K x 4: G^T 1 and G^T (Y_j - mean Y_j), j = 0..2
  // Sliding penalty: mu / (2 sigma^2) sum_m |(I - n_m n_m^T) v_m|^2, the
  // tangential part of each displacement, costed like a misfit mu times its
  // size. 0 = Myronenko's model (the columns of C decouple).
  double sliding = 0.0;
  Eigen::MatrixXd tangent;  // 3K x 3K, lower triangle: sum_m (I - n n^T) (x) G_m^T G_m, vec(C) column-major
};

// ---------------------------------------------------------------------------
// Adapters

// What the linear models share: parameters P with apply(Y), no
// deformation, no regulariser. Their 12 numbers are (A, t), A column-major.
template <class P>
struct LinearModel {
  static constexpr bool kDeformable = false;
  P p;
  [[nodiscard]] MatrixX3d apply(const MatrixX3d& Y) const { return p.apply(Y); }
  [[nodiscard]] double penalty(double) const { return 0.0; }
};

// Rigid with optional scale: s R y + t. set_params projects s R back onto a
// similarity (polar decomposition: nearest rotation, mean singular value as
// scale); turn() turns the transform by Rc about the fixed set's origin.
struct RigidModel : LinearModel<RigidParams> {
  bool scale = true;
  [[nodiscard]] Eigen::VectorXd params() const;
  void set_params(const Eigen::VectorXd& v);
  double mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double sigma2);
  void turn(const Eigen::Matrix3d& Rc);
};

// Affine: B y + t.
struct AffineModel : LinearModel<AffineParams> {
  [[nodiscard]] Eigen::VectorXd params() const;
  void set_params(const Eigen::VectorXd& v);
  double mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double sigma2);
  void turn(const Eigen::Matrix3d& Rc);
};

// Nonrigid: Y + G C over the current level's kernel G, with coefficients C
// shared by all levels (the control points stay fixed).
struct NonrigidField {
  static constexpr bool kDeformable = true;
  NonrigidModel kernel;  // for the current level's Y
  Eigen::MatrixX3d C;    // K x 3 coefficients, shared by all levels
  double lambda = 3.0;
  void set_kernel(Eigen::MatrixXd G, const Eigen::MatrixXd& Gkk);
  [[nodiscard]] MatrixX3d apply(const MatrixX3d& Y) const;
  [[nodiscard]] Eigen::VectorXd params() const { return Eigen::Map<const Eigen::VectorXd>(C.data(), C.size()); }
  void set_params(const Eigen::VectorXd& v) { C = Eigen::Map<const Eigen::MatrixX3d>(v.data(), C.rows(), 3); }
  // C <- C0 + eta (C - C0), C0 = `from`: over-relaxation. T(Y) is then
  // TY0 + eta (TY - TY0) when both are remembered, without G's product.
  void extrapolate(const Eigen::VectorXd& from, double eta);
  double mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double sigma2);
  // lambda/2 |v|^2_RKHS + mu/(2 sigma^2) sum |tangential v|^2 at the E-step's sigma^2.
  [[nodiscard]] double penalty(double sigma2) const;

 private:
  // T(Y) for the last three C of this level (least recently used replaced):
  // G C is an M x K product (128 MB of G at 80k), and one EM iteration with
  // over-relaxation asks for the start, the M-step's and the relaxed C.
  struct Applied {
    Eigen::MatrixX3d C;
    MatrixX3d TY;
    std::uint64_t used = 0;
  };
  mutable std::array<Applied, 3> applied_;
  mutable std::uint64_t uses_ = 0;
  [[nodiscard]] const Applied* find(const Eigen::MatrixX3d& c) const;
  void remember(const Eigen::MatrixX3d& c, MatrixX3d ty) const;
};

}  // namespace cranio::reg
