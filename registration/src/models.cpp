// The CPD models' parameters and EM adapters (models.h).
#include "models.h"

#include <Eigen/SVD>
#include <algorithm>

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
  applied_ = {};  // a new level: new Y
}

const NonrigidField::Applied* NonrigidField::find(const Eigen::MatrixX3d& c) const {
  for (Applied& a : applied_)
    if (a.used > 0 && a.C.rows() == c.rows() && a.C == c) {
      a.used = ++uses_;
      return &a;
    }
  return nullptr;
}

void NonrigidField::remember(const Eigen::MatrixX3d& c, MatrixX3d ty) const {
  Applied& a = *std::min_element(applied_.begin(), applied_.end(),
                                 [](const Applied& p, const Applied& q) { return p.used < q.used; });
  a.C = c;
  a.TY = std::move(ty);
  a.used = ++uses_;
}

MatrixX3d NonrigidField::apply(const MatrixX3d& Y) const {
  const Applied* a = find(C);
  if (a && a->TY.rows() == Y.rows()) return a->TY;
  MatrixX3d TY = deformed(kernel, Y, C);
  remember(C, TY);
  return TY;
}

void NonrigidField::extrapolate(const Eigen::VectorXd& from, double eta) {
  const Eigen::MatrixX3d C0 = Eigen::Map<const Eigen::MatrixX3d>(from.data(), C.rows(), 3);
  const Applied* a1 = find(C);
  const Applied* a0 = find(C0);
  C = C0 + eta * (C - C0);
  // Both were just used: remember() replaces the third slot.
  if (a0 && a1) remember(C, a0->TY + eta * (a1->TY - a0->TY));
}

double NonrigidField::mstep(const EStep& e, const MatrixX3d& X, const MatrixX3d& Y, double sigma2) {
  MatrixX3d TY;
  const double s2 = mstep_nonrigid(e, X, Y, kernel, lambda, sigma2, C, &TY);
  remember(C, std::move(TY));
  return s2;
}

double NonrigidField::penalty(double sigma2) const {
  double p = 0.5 * lambda * (C.transpose() * kernel.Gkk * C).trace();
  if (kernel.sliding > 0) p += 0.5 * kernel.sliding / sigma2 * tangential_energy(kernel, C);
  return p;
}

}  // namespace cranio::reg
