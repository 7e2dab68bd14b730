// Private: what the head's own anatomy says about its frame, for the
// automatic frame to check the reference fit against (docs/comparison.md,
// "Anatomical check"). Scan coordinates throughout (any pose, mm).
#pragma once

#include <cranio/compare.h>
#include <cranio/core/closest_point.h>

namespace cranio::compare_detail {

// The mirror-symmetry plane found from every direction, not from a guess.
struct SymmetryPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit; its sign means nothing
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // a point on the plane
  double rms_mm = 0.0;                                // mirrored surface on itself, robust RMS
  // The best plane more than distinct_deg from it: its residual over this
  // one's. Near 1 means two planes are about as good (a bare vault: its
  // coronal plane), and the plane decides little.
  double runner_up_ratio = 0.0;
};

SymmetryPlane find_symmetry_plane(const Mesh& scan, const ClosestPoint& closest, const AnatomyOptions& options);

// The nose tip on the mid-sagittal profile: the profile point that stands
// out furthest, relative to its size, from the profile on both sides of it.
struct NoseTip {
  bool found = false;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d outward = Eigen::Vector3d::Zero();  // the profile's outward normal at the tip: anterior-inferior
  // Unit, in the plane, perpendicular to `outward`: the side of the nasal
  // dorsum, which goes on receding to the nasion, against the lips and
  // chin, which stay about as deep as the subnasale. Zero when a side could
  // not be measured.
  Eigen::Vector3d superior = Eigen::Vector3d::Zero();
  double isolation = 0.0;        // its prominence over the best elsewhere on the profile
  double prominence = 0.0;       // how far it stands out from the profile at the probe radius, over that radius
  double dorsum_contrast = 0.0;  // difference of the two sides' depth growth beyond the nose, mm per mm
};

NoseTip find_nose_tip(const Mesh& scan, const SymmetryPlane& plane, const AnatomyOptions& options);

struct Anatomy {
  bool checked = false;
  SymmetryPlane plane;
  NoseTip nose;
};

// Both cues of a scan (nothing when options.enabled is false).
Anatomy read_anatomy(const Mesh& scan, const ClosestPoint& closest, const AnatomyOptions& options);

// How a frame (scan -> LPS rotation) agrees with the cues; the nose tip
// stays in scan coordinates (the caller moves it into LPS).
AnatomyEvidence anatomy_agreement(const Anatomy& anatomy, const Eigen::Matrix3d& scan_to_lps,
                                  const AnatomyOptions& options);

}  // namespace cranio::compare_detail
