// Inputs into patient LPS: a declared orientation code, or the automatic
// head frame.
#include <cranio/core/error.h>
#include <cranio/pipeline.h>

#include <cctype>

namespace cranio {

Eigen::Matrix3d orientation_to_lps(const std::string& code) {
  auto bad = [&] {
    throw InputError("unknown input frame '" + code + "'", {{}, {}, "--input-frame"},
                     "use auto, or a three-letter orientation code such as LPS, RAS or LSA (the directions the +x, +y "
                     "and +z axes point to: L/R, P/A, S/I, each axis once)");
  };
  if (code.size() != 3) bad();
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();  // column i: where input axis i points, in LPS
  bool used[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(code[static_cast<std::size_t>(i)])));
    const int axis = c == 'L' || c == 'R' ? 0 : c == 'P' || c == 'A' ? 1 : c == 'S' || c == 'I' ? 2 : -1;
    if (axis < 0 || used[axis]) bad();
    used[axis] = true;
    M(axis, i) = c == 'L' || c == 'P' || c == 'S' ? 1.0 : -1.0;
  }
  return M;
}

PlacedSurface place_in_lps(const Mesh& input, const std::string& frame, const Mesh* reference_lps,
                           const AutoFrameOptions& options) {
  PlacedSurface out;
  if (frame == "auto") {
    if (reference_lps == nullptr)
      throw InputError("the automatic frame needs a reference head", {{}, {}, "--input-frame"});
    out.estimate = estimate_head_frame(input, *reference_lps, options);
    out.mesh = transformed(input, out.estimate->to_lps);
  } else {
    const Eigen::Matrix3d M = orientation_to_lps(frame);
    out.mesh = input;
    out.mesh.V = input.V * M.transpose();
    // A left-handed code (LAS, RPS, ...) mirrors the surface: flip the faces
    // so that they stay outward.
    if (M.determinant() < 0) out.mesh.F.col(1).swap(out.mesh.F.col(2));
  }
  out.mesh.frame = Frame::Lps;
  return out;
}

}  // namespace cranio
