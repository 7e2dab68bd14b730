// Inputs into patient LPS: a declared orientation code, or the automatic
// head frame.
#include <cranio/core/error.h>
#include <cranio/io/landmark_io.h>
#include <cranio/io/mesh_io.h>
#include <cranio/pipeline.h>
#include <cranio/synth.h>

#include <cctype>
#include <cstdio>

namespace cranio {

Eigen::Matrix3d orientation_to_lps(const std::string& code) {
  auto bad = [&] {
    throw InputError(
        "unknown input frame '" + code + "'", {{}, {}, "--input-frame"},
        "use auto, landmarks:FILE, or a three-letter orientation code such as LPS, RAS or LSA (the directions "
        "the +x, +y and +z axes point to: L/R, P/A, S/I, each axis once)");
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

namespace {

constexpr const char* kLandmarksPrefix = "landmarks:";

// A mirror (det R < 0) turns the faces inside out: flip them back.
Mesh moved(const Mesh& input, const Similarity& T) {
  Mesh m = transformed(input, T);
  if (T.R.determinant() < 0) flip_faces(m);
  return m;
}

}  // namespace

std::vector<Mesh> default_frame_references(const HeadOptions& head, const FaceCutOptions& cut) {
  HeadOptions o = head;
  o.face = true;
  std::vector<Mesh> out;
  out.push_back(infant_head(o).clean);
  out.push_back(face_cut(out.front(), cut).mesh);
  out.push_back(bundled_template_vault());
  return out;
}

PlacedSurface place_in_lps(const Mesh& input, const std::string& frame, const std::vector<Mesh>* references_lps,
                           const AutoFrameOptions& options) {
  PlacedSurface out;
  InputFrame& f = out.frame;
  if (frame == "auto") {
    if (references_lps == nullptr || references_lps->empty())
      throw InputError("the automatic frame needs a reference head", {{}, {}, "--input-frame"});
    f.method = "auto";
    std::vector<const Mesh*> refs;
    for (const Mesh& r : *references_lps) refs.push_back(&r);
    f.estimate = estimate_head_frame(input, refs, options);
    f.to_lps = f.estimate->to_lps;
    f.confidence = f.estimate->confidence;
  } else if (frame.rfind(kLandmarksPrefix, 0) == 0) {
    const std::string file = frame.substr(std::string(kLandmarksPrefix).size());
    if (file.empty())
      throw InputError("landmarks: needs a file", {{}, {}, "--input-frame"}, "write --input-frame landmarks:FILE");
    const LandmarkSet set = read_landmarks(file);
    f.method = "landmarks";
    f.landmark_coordinates = set.coordinate_system;
    try {
      f.landmarks = landmark_head_frame(set, &input, options.landmarks);
    } catch (const InputError& e) {
      throw with_file(e, file);
    }
    f.to_lps = f.landmarks->to_lps;
  } else {
    f.method = "code";
    f.to_lps.R = orientation_to_lps(frame);
    for (char c : frame) f.code += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  out.mesh = moved(input, f.to_lps);
  out.mesh.frame = Frame::Lps;
  // Vector arrays carried by the input (its normals) turn with it.
  if (auto it = out.mesh.arrays.find("Normals"); it != out.mesh.arrays.end() && it->second.cols() == 3)
    it->second = it->second * f.to_lps.R.transpose();
  return out;
}

void require_confident_frame(const InputFrame& frame, bool accept, const std::string& file) {
  if (frame.method != "auto" || frame.confidence != "low" || accept) return;
  throw InputError("the automatic frame has low confidence (" + frame_fit_text(*frame.estimate) + " to the reference" +
                       anatomy_text(frame.estimate->anatomy) + ")",
                   {file, {}, "--input-frame"},
                   "pass the scan's orientation (--input-frame LPS, RAS, ...) or its landmarks (--input-frame "
                   "landmarks:FILE), or --accept-low-confidence to go on and check the orientation by eye");
}

bool is_ct_input(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec) || !is_mesh_file(path);
}

void require_lps_for_ct(const FrameRequest& rq, const std::string& file) {
  const std::string& f = rq.frame;
  const bool lps = f != "auto" && f.rfind(kLandmarksPrefix, 0) != 0 && orientation_to_lps(f).isIdentity();
  if (!lps)
    throw InputError("a CT is placed in LPS by its own headers", {file, {}, "--input-frame"},
                     "leave --input-frame out for CT input; it applies to surface meshes");
}

PlacedSurface read_in_lps(const std::string& file, const FrameRequest& rq, const Run& run,
                          std::vector<Mesh>* reference_cache, const std::string& role) {
  if (is_ct_input(file)) {
    require_lps_for_ct(rq, file);
    CtSurface cs = ct_to_surface(file, "", run);
    PlacedSurface p;
    p.mesh = std::move(cs.surface.mesh);
    p.mesh.frame = Frame::Lps;
    p.frame.method = "code";
    p.frame.code = "LPS";
    p.units.units = "mm";
    p.from_ct = true;
    if (cs.read.source == "dicom" && !cs.read.series.files.empty()) p.dicom_file = cs.read.series.files.front();
    return p;
  }
  SurfaceInput in = read_surface(file, run, {}, role);
  PlacedSurface p = place_input(in.mesh, file, rq, run, reference_cache);
  p.units = in.units;
  return p;
}

PlacedSurface place_input(const Mesh& input, const std::string& file, const FrameRequest& rq, const Run& run,
                          std::vector<Mesh>* reference_cache) {
  std::vector<Mesh> local;
  std::vector<Mesh>& references = reference_cache != nullptr ? *reference_cache : local;
  if (rq.frame == "auto" && references.empty()) {
    if (rq.reference.empty())
      references = default_frame_references(run.settings.head, run.settings.frame.face_cut);
    else
      references.push_back(read_mesh(rq.reference));
  }
  PlacedSurface p;
  try {
    p = place_in_lps(input, rq.frame, &references, run.settings.frame);
  } catch (const InputError& e) {
    if (e.context().file.empty()) throw with_file(e, file);
    throw;
  }
  run.info(std::filesystem::path(file).filename().string() + ": frame " + input_frame_text(p.frame));
  require_confident_frame(p.frame, rq.accept_low_confidence, file);
  return p;
}

}  // namespace cranio
