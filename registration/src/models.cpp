// The CPD models' parameters and EM adapters (models.h).
#include "models.h"

#include <Eigen/SVD>

#include "mstep.h"

namespace cranio::reg {

MatrixX3d RigidParams::apply(const MatrixX3d& Y) const {
  MatrixX3d out = s * (Y * R.transpose());
  out.rowwise() += t.transpose();
  return out;
}

MatrixX3d AffineParams::apply(const MatrixX3d& Y) const {
  MatrixX3d out = Y * B.transpose();
  out.rowwise() += t.transpose();
  return out;
}

Eigen::VectorXd RigidModel::params() const {
  Eigen::VectorXd v(12);
  Eigen::Map<Eigen::Matrix3d>(v.data()) = p.s * p.R;
  v.tail<3>() = p.t;
  return v;
}

void RigidModel::set_params(const Eigen::VectorXd& v) {
  const Eigen::Matrix3d A = Eigen::Map<const Eigen::Matrix3d>(v.data());
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  p.R = svd.matrixU() * D * svd.matrixV().transpose();
  p.s = scale ? (svd.singularValues().array() * D.diagonal().array()).sum() / 3.0 : 1.0;
  p.t = v.tail<3>();
}

double RigidModel::mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double) {
  return mstep_rigid(e, X, Y, scale, p);
}

void RigidModel::turn(const Eigen::Matrix3d& Rc) {
  p.R = Rc * p.R;
  p.t = Rc * p.t;
}

Eigen::VectorXd AffineModel::params() const {
  Eigen::VectorXd v(12);
  Eigen::Map<Eigen::Matrix3d>(v.data()) = p.B;
  v.tail<3>() = p.t;
  return v;
}

void AffineModel::set_params(const Eigen::VectorXd& v) {
  p.B = Eigen::Map<const Eigen::Matrix3d>(v.data());
  p.t = v.tail<3>();
}

double AffineModel::mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double) {
  return mstep_affine(e, X, Y, p);
}

void AffineModel::turn(const Eigen::Matrix3d& Rc) {
  p.B = Rc * p.B;
  p.t = Rc * p.t;
}

void NonrigidField::set_kernel(Eigen::MatrixXd G, const Eigen::MatrixXd& Gkk) {
  kernel.G = std::move(G);
  kernel.Gkk = Gkk;
  cached_C.resize(0, 3);
}

MatrixX3d NonrigidField::apply(const MatrixX3d& Y) const {
  if (cached_C.rows() != C.rows() || cached_C != C || cached_TY.rows() != Y.rows()) {
    cached_TY = deformed(kernel, Y, C);
    cached_C = C;
  }
  return cached_TY;
}

double NonrigidField::mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double sigma2) {
  const double s2 = mstep_nonrigid(e, X, Y, kernel, lambda, sigma2, C, &cached_TY);
  cached_C = C;
  return s2;
}

double NonrigidField::penalty(double sigma2) const {
  double p = 0.5 * lambda * (C.transpose() * kernel.Gkk * C).trace();
  if (kernel.sliding > 0) p += 0.5 * kernel.sliding / sigma2 * tangential_energy(kernel, C);
  return p;
}

}  // namespace cranio::reg
