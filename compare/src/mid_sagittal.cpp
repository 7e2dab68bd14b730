// Mid-sagittal plane of a roughly placed head from its own mirror symmetry.
#include "mid_sagittal.h"

#include <cranio/registration.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace cranio::compare_detail {

MidSagittal mid_sagittal_plane(const MatrixX3d& P) {
  MidSagittal out;
  out.centre = P.colwise().mean().transpose();
  MatrixX3d M = P;
  M.col(0) = 2.0 * out.centre.x() - M.col(0).array();
  CpdOptions sym;
  sym.estimate_scale = false;
  const RegistrationResult mr = register_cpd(M, P, sym);
  out.rms_mm = mr.rms;
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 0) = -1.0;
  const Eigen::Matrix3d reflection = mr.similarity.R * S;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (reflection + reflection.transpose()));
  out.normal = es.eigenvectors().col(0);  // eigenvalue -1
  if (out.normal.x() < 0) out.normal = -out.normal;
  return out;
}

Similarity turn_about(const Eigen::Vector3d& centre, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Similarity fix;
  fix.R = Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
  fix.t = centre - fix.R * centre;
  return fix;
}

}  // namespace cranio::compare_detail
