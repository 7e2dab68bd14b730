// Private: CPD M-steps (Myronenko & Song 2010, Figs. 2, 3 and 4), all in
// normalised coordinates. Each returns the new sigma^2.
#pragma once

#include <cranio/core/mesh.h>

#include "estep.h"
#include "models.h"

namespace cranio::reg {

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
