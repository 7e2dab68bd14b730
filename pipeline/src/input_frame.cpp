// Inputs into patient LPS: declared frames, or the automatic head frame.
#include <cranio/core/error.h>
#include <cranio/pipeline.h>

namespace cranio {

PlacedSurface place_in_lps(const Mesh& input, const std::string& frame, const Mesh* reference_lps,
                           const AutoFrameOptions& options) {
  PlacedSurface out;
  if (frame == "lps" || frame == "ras") {
    out.mesh = input;
    if (frame == "ras") {  // RAS -> LPS: x and y flip
      out.mesh.V.col(0) *= -1.0;
      out.mesh.V.col(1) *= -1.0;
    }
  } else if (frame == "auto") {
    if (reference_lps == nullptr)
      throw InputError("the automatic frame needs a reference head", {{}, {}, "--input-frame"});
    out.estimate = estimate_head_frame(input, *reference_lps, options);
    out.mesh = transformed(input, out.estimate->to_lps);
  } else {
    throw InputError("unknown input frame '" + frame + "'", {{}, {}, "--input-frame"}, "use lps, ras or auto");
  }
  out.mesh.frame = Frame::Lps;
  return out;
}

}  // namespace cranio
