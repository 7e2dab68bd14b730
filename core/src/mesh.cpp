#include <cranio/core.h>

#include "cranio_version.h"

namespace cranio {

const char* version() {
  return CRANIO_VERSION_STRING;
}

Eigen::Matrix4d Similarity::matrix() const {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = scale * R;
  M.topRightCorner<3, 1>() = t;
  return M;
}

Similarity Similarity::inverse() const {
  CRANIO_ASSERT(scale > 0.0, "similarity scale must be positive");
  Similarity inv;
  inv.scale = 1.0 / scale;
  inv.R = R.transpose();
  inv.t = -(inv.scale * (inv.R * t));
  return inv;
}

MatrixX3d Similarity::apply(const MatrixX3d& V) const {
  MatrixX3d out = (scale * (V * R.transpose())).eval();
  out.rowwise() += t.transpose();
  return out;
}

Similarity operator*(const Similarity& a, const Similarity& b) {
  Similarity c;
  c.scale = a.scale * b.scale;
  c.R = a.R * b.R;
  c.t = a.scale * (a.R * b.t) + a.t;
  return c;
}

Mesh transformed(const Mesh& mesh, const Similarity& T) {
  Mesh out = mesh;
  out.V = T.apply(mesh.V);
  return out;
}

std::string frame_name(Frame frame) {
  switch (frame) {
    case Frame::Lps:
      return "lps";
    case Frame::Head:
      return "head";
    case Frame::Unknown:
      break;
  }
  return "unknown";
}

Frame frame_from_name(const std::string& name) {
  if (name == "lps") return Frame::Lps;
  if (name == "head") return Frame::Head;
  if (name == "unknown") return Frame::Unknown;
  throw InputError("unknown frame '" + name + "'", {}, "use one of: lps, head, unknown");
}

}  // namespace cranio
