// Input frames: how a surface is moved into patient LPS.
// Part of the pipeline stage (cranio/pipeline.h, docs/architecture.md).
#pragma once

#include <cranio/pipeline/settings.h>

namespace cranio {

// ---------------------------------------------------------------------------
// Input frames

// The rotation (or reflection) taking coordinates in the frame named by a
// three-letter orientation code into LPS: each letter is the direction the
// +x, +y, +z axes point to (L/R, P/A, S/I), e.g. "LPS" (identity), "RAS",
// "LSA"; case-insensitive. Throws InputError for anything else.
Eigen::Matrix3d orientation_to_lps(const std::string& code);

// How an input was moved into LPS, whatever --input-frame named.
struct InputFrame {
  std::string method;  // "code" (an orientation code), "auto" or "landmarks"
  std::string code;    // the orientation code, upper case ("code" only)
  // x_lps = R x + t. R is a rotation, or a reflection for a left-handed
  // code (RPS, LAS, ...); scale 1.
  Similarity to_lps;
  // "declared" for codes and landmarks; the estimate's for auto.
  std::string confidence = "declared";
  std::optional<FrameEstimate> estimate;   // auto only
  std::optional<LandmarkFrame> landmarks;  // landmarks only
  std::string landmark_coordinates;        // what the landmark file declares (LPS, RAS or empty)
};

// Moves a surface into LPS. `frame`: an orientation code (above), "auto"
// (orientation estimated against the heads `references_lps`, the best
// fitting one used), or "landmarks:FILE"
// (docs/comparison.md, "Landmark frames").
struct PlacedSurface {
  Mesh mesh;  // LPS, mm
  InputFrame frame;
  UnitsResult units;     // what the file was read in ("mm" for a CT)
  bool from_ct = false;  // a CT turned into its skin surface (placed by its headers)
  // A DICOM CT: the first file of the series read, whose header names the
  // patient's study for --dicom-out (read only then; never written out).
  std::string dicom_file;
};
PlacedSurface place_in_lps(const Mesh& input, const std::string& frame, const std::vector<Mesh>* references_lps,
                           const AutoFrameOptions& options);
// The automatic frame's references when none is given: the generated head
// of `head` with a face and neck, the same cut below the brow as stored
// surfaces are (face_cut), and the bundled template's vault (a real one),
// for scans of the vault alone.
std::vector<Mesh> default_frame_references(const HeadOptions& head, const FaceCutOptions& cut);
// Throws InputError (exit 3) for an automatic frame of low confidence,
// unless `accept` (--accept-low-confidence). `file` names the input.
void require_confident_frame(const InputFrame& frame, bool accept, const std::string& file);
// What a command was told about its input's frame.
struct FrameRequest {
  std::string frame = "lps";           // --input-frame
  std::string reference;               // auto: LPS reference head file; empty: default_frame_references
  bool accept_low_confidence = false;  // --accept-low-confidence
};
// True when `path` is a CT (a folder, or a file that is not a mesh format).
bool is_ct_input(const std::string& path);
// Throws InputError unless `request` leaves a CT in its headers' LPS.
void require_lps_for_ct(const FrameRequest& request, const std::string& file);
// Reads the surface `file` in [input] units and places it (errors name the
// file); a CT (is_ct_input) is turned into its skin surface and stays in
// its headers' LPS. With auto, the reference heads are made once and kept
// in `reference_cache` when given.
PlacedSurface read_in_lps(const std::string& file, const FrameRequest& request, const Run& run,
                          std::vector<Mesh>* reference_cache = nullptr, const std::string& role = {});
// The same for a surface already read from `file`.
PlacedSurface place_input(const Mesh& input, const std::string& file, const FrameRequest& request, const Run& run,
                          std::vector<Mesh>* reference_cache = nullptr);
nlohmann::json anatomy_json(const AnatomyEvidence& anatomy);
// "; the frame contradicts the head's own anatomy ..." or empty.
std::string anatomy_text(const AnatomyEvidence& anatomy);
nlohmann::json frame_estimate_json(const FrameEstimate& estimate);
// {"method", "confidence", "to_lps": {"rotation", "translation"}, ...}.
nlohmann::json input_frame_json(const InputFrame& frame);
// One line for people: "auto, confidence high (fit median 1.2 mm)".
std::string input_frame_text(const InputFrame& frame);
// "fit median X mm", or that most of the scan lies off the reference.
std::string frame_fit_text(const FrameEstimate& estimate);

}  // namespace cranio
