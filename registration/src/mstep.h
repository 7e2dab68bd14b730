// Private: CPD M-steps (Myronenko & Song 2010, Figs. 2, 3 and 4), all in
// normalised coordinates. Each returns the new sigma^2.
#pragma once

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

// Y + G C: the moved points of the field with coefficients C (K x 3).
[[nodiscard]] MatrixX3d deformed(const NonrigidModel& model, const MatrixX3d& Y, const Eigen::MatrixX3d& C);

// Fills model.tangent from unit normals (#rows of G x 3; the sign does not matter).
void set_tangent(NonrigidModel& model, const MatrixX3d& normals);
// sum_m |(I - n n^T) v_m|^2 for the field G C (uses model.tangent).
double tangential_energy(const NonrigidModel& model, const Eigen::MatrixX3d& C);

// Fills model.moments for the rows Y that G was built on.
void set_moments(NonrigidModel& model, const MatrixX3d& Y);

double mstep_rigid(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, bool estimate_scale, RigidParams& p);
double mstep_affine(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, AffineParams& p);
// `sigma2` is the current variance (it weights the regulariser).
double mstep_nonrigid(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, const NonrigidModel& model, double lambda,
                      double sigma2, Eigen::MatrixX3d& C, MatrixX3d* TY_out = nullptr);

// Gaussian kernel matrix exp(-|a_i - b_j|^2 / 2 beta^2), rows of A x rows of B.
Eigen::MatrixXd gaussian_kernel(const MatrixX3d& A, const MatrixX3d& B, double beta);

}  // namespace cranio::reg
