// The comparison framework of thesis chapter 3: false colour (3.10),
// curvature normalisation (3.11), curvature difference (3.12), the weighted
// normal histogram with flatness and asymmetry scores (3.13, 3.14) and the
// relative changed surface area (3.15, 3.16). Choices where the thesis is
// vague or numerically unsafe are documented in docs/comparison.md.
//
// Head frame (docs/conventions.md): +x patient left, +y superior,
// +z anterior, right-handed, origin at the head centre. Normals passed to
// flatness_scores() are in this frame; the histogram itself is taken in the
// thesis's frame (+x patient right, +y inferior, +z anterior: the head frame
// turned 180 degrees about z), the only frame in which the thesis's bands
// and its sign convention agree with each other (docs/comparison.md).
#pragma once

#include <cranio/core/landmarks.h>
#include <cranio/core/mesh.h>
#include <cranio/core/mesh_info.h>
#include <cranio/registration.h>
#include <cranio/surface.h>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace cranio {

// Negative curvature in c(K) = 1 - exp(-alpha K), which the thesis leaves
// undefined (it goes below 0, and to -inf for very concave points).
enum class NegativeCurvature {
  Clamp,   // c = max(0, 1 - exp(-alpha K)): concave reads as flat (blue)
  Signed,  // c = 0.5 + 0.5 sign(K) (1 - exp(-alpha |K|)): flat is green, concave blue, convex red
};

// The denominator of formula 3.12, which vanishes when K(x) + K(y) ~ 0.
enum class DifferenceDenominator {
  GuardedSum,  // thesis: |K(x) + K(y)|
  AbsSum,      // |K(x)| + |K(y)|: the ratio stays in [0, 1]
  // Both are floored at dc_epsilon * mean(|K(x)| + |K(y)|) over the mesh.
};

// [compare.indices.reference]: indices on published reference curves.
struct GrowthReferenceOptions {
  // CSV "Age (years),CI male,CI female", one row per age; empty: the curve
  // built into cranio (data/normative-growth/CI.csv, cuMIP's normative
  // cranial growth reference, MIT).
  std::string ci_curve;
  // The curve holds means only. SD of the cephalic index within an age
  // group, from Likus et al. 2014 (CT, 180 Caucasian children 0-36 months:
  // 81.45 +- 7.06). Percentiles are only as good as this figure.
  double ci_sd = 7.06;
  // The curve is measured on the cranial bone, cranio measures the skin.
  // The bone-equivalent index removes this soft-tissue thickness from each
  // end of the width and the length: 100 (W - 2t) / (L - 2t).
  double soft_tissue_mm = 3.0;

  template <class V>
  void visit(V& v) {
    v("ci_curve", ci_curve);
    v("ci_sd", ci_sd);
    v("soft_tissue_mm", soft_tissue_mm);
  }
};

// Clinical head indices (docs/indices.md); section [compare.indices].
struct IndexOptions {
  double diagonal_angle_deg = 30.0;  // CVAI diagonals, from the antero-posterior axis
  double plane_step_mm = 1.0;        // search step for the maximum-circumference plane
  // The plane is searched between these fractions of the head's height
  // from its bottom and from its top: below lie the face and neck, above it
  // sections shrink anyway.
  double plane_band_bottom = 0.3;
  double plane_band_top = 0.2;
  double open_rim_margin_mm = 1.0;   // rim edges this far above the plane leave the vault open (no volume)
  GrowthReferenceOptions reference;  // [compare.indices.reference]
  HoleFillingOptions fill_holes;     // [compare.indices.fill_holes], starting from [fill_holes]

  template <class V>
  void visit(V& v) {
    v("diagonal_angle_deg", diagonal_angle_deg);
    v("plane_step_mm", plane_step_mm);
    v("plane_band_bottom", plane_band_bottom);
    v("plane_band_top", plane_band_top);
    v("open_rim_margin_mm", open_rim_margin_mm);
  }
  template <class S>
  void subsections(S& s) {
    s.section("reference", reference);
    s.shared("fill_holes", fill_holes);
  }
};

// Which flatness and asymmetry measure metrics.json's LAFS ... PAS hold.
enum class FlatnessMeasure {
  SectorVolume,     // share of the head's volume in each sector (default; docs/comparison.md)
  ThesisHistogram,  // formula 3.13/3.14 as written (the thesis preset)
};

// [compare.quality]: whether b's registration landed it on a
// (docs/comparison.md, "Registration quality"). Gross failures only: a
// comparison measures real differences (a flattening, a surgery), so the
// limits are far from what a right registration gives, and partial
// coverage (a face capture against a vault) is not counted against it.
struct CompareQualityOptions {
  bool enabled = true;               // refuse a failed registration (compare --accept-poor-registration goes on)
  double overlap_distance_mm = 5.0;  // a point of b counts as on a within this
  double min_overlap = 0.5;          // share of b's covered points on a
  double max_median_mm = 3.0;        // median distance of b's covered points to a
  double max_rotation_deg = 45.0;    // both come in LPS by their frames; a larger turn means another frame

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("overlap_distance_mm", overlap_distance_mm);
    v("min_overlap", min_overlap);
    v("max_median_mm", max_median_mm);
    v("max_rotation_deg", max_rotation_deg);
  }
};

// [compare.curvature]: the normalised curvatures and their difference
// (formulas 3.11, 3.12, 3.15).
struct CurvatureOptions {
  double alpha_principal = 40.0;                    // mm; c(K) for k1, k2 and H (thesis: 40)
  double alpha_gaussian = 2000.0;                   // mm^2; c(K) for K (thesis: 2000)
  double beta = 2.5;                                // curvature difference 3.12 (thesis: 2.5)
  std::vector<double> thresholds{0.25, 0.5, 0.75};  // t of 3.15 (thesis)
  NegativeCurvature negative_curvature = NegativeCurvature::Signed;
  DifferenceDenominator dc_denominator = DifferenceDenominator::AbsSum;
  double dc_epsilon = 0.01;  // denominator floor, relative to the mesh mean of |K(x)| + |K(y)|

  template <class V>
  void visit(V& v) {
    v("alpha_principal", alpha_principal);
    v("alpha_gaussian", alpha_gaussian);
    v("beta", beta);
    v("thresholds", thresholds);
    v.choice("negative_curvature", negative_curvature,
             {{"clamp", NegativeCurvature::Clamp}, {"signed", NegativeCurvature::Signed}});
    v.choice("dc_denominator", dc_denominator,
             {{"guarded_sum", DifferenceDenominator::GuardedSum}, {"abs_sum", DifferenceDenominator::AbsSum}});
    v("dc_epsilon", dc_epsilon);
  }
};

// [compare.histogram]: the normal histogram (3.13) and the thesis's
// flatness bands on it (3.14).
struct NormalHistogramOptions {
  int azimuth_bins = 12;  // thesis: 12 x 12
  int elevation_bins = 12;
  // Elevation bands of the flatness scores, degrees, in the thesis frame
  // (y inferior, so negative elevation points up): the forehead band is the
  // thesis's -45..-15; the posterior band covers the parieto-occipital flat
  // of positional plagiocephaly (Atmosukarto et al.), 0..30 degrees up.
  double anterior_elevation_min_deg = -45.0;
  double anterior_elevation_max_deg = -15.0;
  double posterior_elevation_min_deg = -30.0;
  double posterior_elevation_max_deg = 0.0;
  bool area_weighted = false;  // weight c(H) by vertex area (density-independent)

  template <class V>
  void visit(V& v) {
    v("azimuth_bins", azimuth_bins);
    v("elevation_bins", elevation_bins);
    v("anterior_elevation_min_deg", anterior_elevation_min_deg);
    v("anterior_elevation_max_deg", anterior_elevation_max_deg);
    v("posterior_elevation_min_deg", posterior_elevation_min_deg);
    v("posterior_elevation_max_deg", posterior_elevation_max_deg);
    v("area_weighted", area_weighted);
  }
};

// [compare.sectors]: the sector-volume flatness measure (docs/comparison.md).
struct SectorOptions {
  // How far the sectors reach from the anterior (posterior) midline towards
  // the side, degrees: 90 covers the whole quadrant, so a flattening
  // anywhere in it counts fully (the thesis bands stop at 60).
  double reach_deg = 90.0;
  // Elevation limits, degrees above the horizontal (head frame), seen from
  // the centre of the sphere fitted to the surface. Wider than the thesis's
  // normal bands: a sloping forehead faces 15-45 degrees up where it lies
  // 3-50 degrees up from the centre (docs/comparison.md).
  double anterior_min_deg = 0.0;
  double anterior_max_deg = 60.0;
  double posterior_min_deg = -15.0;
  double posterior_max_deg = 45.0;

  template <class V>
  void visit(V& v) {
    v("reach_deg", reach_deg);
    v("anterior_min_deg", anterior_min_deg);
    v("anterior_max_deg", anterior_max_deg);
    v("posterior_min_deg", posterior_min_deg);
    v("posterior_max_deg", posterior_max_deg);
  }
};

struct CompareOptions {
  FlatnessMeasure flatness_measure = FlatnessMeasure::SectorVolume;
  CurvatureOptions curvature;        // [compare.curvature]
  NormalHistogramOptions histogram;  // [compare.histogram]; its bins also bin the sector volumes for display
  SectorOptions sectors;             // [compare.sectors]
  // [compare.decimation]: both surfaces are decimated first when a target
  // is set, as the thesis did (section 3.6.1: about 8000 vertices). 0 keeps them.
  DecimationOptions decimation;
  // The stages the comparison runs, each its own config section:
  // [compare.registration] and [compare.features] start from [registration]
  // and [features] and override key by key (docs/architecture.md).
  // CPD on 20k-point subsets: the refinement below fits the pose on every
  // point ([compare.registration] linear_points in the default preset).
  CpdOptions registration{.linear_points = 20000};
  // [compare.refine]: CPD's pose refined point to plane onto a's surface,
  // with Huber weights, so that the flattening being measured does not pull
  // the pose (docs/comparison.md, "Registration"). max_iterations = 0: CPD
  // alone (the thesis preset). Tukey's phase on: a pose that keeps no pull
  // of the deformity.
  SurfaceRefineOptions refine{.tukey_c = 4.685};
  FeatureOptions features;
  IndexOptions indices;           // [compare.indices]
  CompareQualityOptions quality;  // [compare.quality]

  // The keys of [compare] itself; the nested sections are visited by the
  // settings tree.
  template <class V>
  void visit(V& v) {
    v.choice(
        "flatness_measure", flatness_measure,
        {{"sector_volume", FlatnessMeasure::SectorVolume}, {"thesis_histogram", FlatnessMeasure::ThesisHistogram}});
  }
  template <class S>
  void subsections(S& s) {
    s.section("curvature", curvature);
    s.section("histogram", histogram);
    s.section("sectors", sectors);
    s.section("decimation", decimation);
    s.shared("registration", registration);
    s.section("refine", refine);
    s.shared("features", features);
    s.section("indices", indices);
    s.section("quality", quality);
  }
};

// LPS (+x left, +y posterior, +z superior) to the head frame, for a head
// whose centre is `origin_lps`.
Similarity lps_to_head(const Eigen::Vector3d& origin_lps);

// Head frame from anatomical landmarks (docs/comparison.md, "Landmark
// frames"): +x (left) along the right-to-left ear pair (porion, else
// tragion, else euryon); the horizontal plane holds that axis and the
// Frankfurt line to orbitale, or, without orbitale, the head-length line
// from opisthocranion (or opisthion) to glabella (or nasion, sellion);
// +y posterior in it, +z = x × y superior; origin on the ear axis, in the
// mid-sagittal plane of the midline landmarks. Section [frame.landmarks].
struct LandmarkFrameOptions {
  // The landmarks the frame uses must lie on the scan: a median distance
  // above this means they belong to other coordinates (another export,
  // RAS against LPS), and the frame is refused.
  double max_surface_distance_mm = 40.0;
  // Left and right points closer than this (mm) give no usable left-right
  // axis: an infant's tragia are about 100 mm apart.
  double min_lateral_width_mm = 30.0;

  template <class V>
  void visit(V& v) {
    v("max_surface_distance_mm", max_surface_distance_mm);
    v("min_lateral_width_mm", min_lateral_width_mm);
  }
};

struct LandmarkFrame {
  Similarity to_lps;               // proper rotation and translation, scale 1
  std::string definition;          // "frankfurt" or "head_length"
  std::vector<std::string> used;   // the names it was built from, as in the file
  double surface_median_mm = 0.0;  // median distance of those to the surface (NaN without one)
};

// `surface` may be null (no distance check). Throws InputError naming the
// missing landmarks, repeated names, coincident points, and landmarks that
// contradict each other (nasion below the Frankfurt plane: a mirrored scan).
LandmarkFrame landmark_head_frame(const LandmarkSet& landmarks, const Mesh* surface,
                                  const LandmarkFrameOptions& options = {});

// The anatomical check of the automatic frame (docs/comparison.md,
// "Anatomical check"): the mirror-symmetry plane searched from every
// direction, and the nose tip on its profile, with the side of the nasal
// dorsum. Section [frame.anatomy]. Lengths in mm (scans are in mm by then).
struct AnatomyOptions {
  bool enabled = true;
  int symmetry_directions = 600;  // plane normals tried, evenly over a hemisphere
  int symmetry_points = 500;      // points mirrored per direction
  int symmetry_candidates = 3;    // best distinct directions refined onto the surface
  double symmetry_distinct_deg = 25.0;
  // Mirrored points further than this share of the scan's RMS radius from
  // the surface count as this far (a hand, an open rim, a marker).
  double symmetry_cap = 0.08;
  // The plane decides the left-right axis only when the next best plane's
  // residual is at least this many times its own (a bare vault's coronal
  // plane comes close).
  double min_symmetry_contrast = 1.3;
  double profile_band_mm = 2.0;  // half-width of the mid-sagittal profile (at least 3/4 of the mean edge)
  // The profile is not probed across an open rim or a crease (faces more
  // than crease_deg apart: a closed cut below the neck).
  double crease_deg = 60.0;
  double min_rim_mm = 60.0;  // open boundaries shorter than this are holes, not rims
  // Points closer than this (or than the probe radius) to a rim or crease
  // are not probed: a capture's cut edge curls; nostrils open within 5 mm
  // of the tip.
  double rim_clearance_mm = 5.0;
  // Probe radii for the nose's prominence: a profile point's recession on
  // both sides at this distance, over the distance, is its prominence. For
  // a head dorsum_reference_width_mm wide; scaled with the width, like the
  // isolation distance and the dorsum window.
  double nose_radius_min_mm = 8.0;
  double nose_radius_max_mm = 26.0;
  int nose_radius_steps = 4;
  double min_nose_prominence = 0.3;  // a vault stands out about r / 2R (0.1-0.16); a nose 0.35-0.6
  // ... and at least min_nose_isolation times as much as any profile point
  // further than nose_isolation_mm from it (scaled like the dorsum window).
  double nose_isolation_mm = 40.0;
  double min_nose_isolation = 1.3;
  // The dorsum's side: below the tip the profile runs down the lips and
  // chin about as deep as the subnasale, above it the dorsum goes on
  // receding to the nasion. Over distances dorsum_from_mm..dorsum_to_mm from
  // the tip (for a head dorsum_reference_width_mm wide along the plane's
  // normal; scaled with the width) the superior side's depth grows faster;
  // the side is decided when the two growth rates (mm per mm) differ by at
  // least min_dorsum_contrast.
  double dorsum_from_mm = 24.0;
  double dorsum_to_mm = 40.0;
  double dorsum_reference_width_mm = 150.0;
  double min_dorsum_contrast = 0.2;
  // A frame agrees with the anatomy when its x axis lies within this of the
  // plane's normal, and the nose tip's outward normal within
  // max_nose_anterior_deg of anterior, on the dorsum's side superior.
  double agree_lateral_deg = 10.0;
  double max_nose_anterior_deg = 70.0;
  MirrorPlaneOptions mirror;  // [frame.anatomy.mirror]: the robust fit that refines each candidate plane

  template <class S>
  void subsections(S& s) {
    s.section("mirror", mirror);
  }
  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("symmetry_directions", symmetry_directions);
    v("symmetry_points", symmetry_points);
    v("symmetry_candidates", symmetry_candidates);
    v("symmetry_distinct_deg", symmetry_distinct_deg);
    v("symmetry_cap", symmetry_cap);
    v("min_symmetry_contrast", min_symmetry_contrast);
    v("profile_band_mm", profile_band_mm);
    v("crease_deg", crease_deg);
    v("min_rim_mm", min_rim_mm);
    v("rim_clearance_mm", rim_clearance_mm);
    v("nose_radius_min_mm", nose_radius_min_mm);
    v("nose_radius_max_mm", nose_radius_max_mm);
    v("nose_radius_steps", nose_radius_steps);
    v("min_nose_prominence", min_nose_prominence);
    v("nose_isolation_mm", nose_isolation_mm);
    v("min_nose_isolation", min_nose_isolation);
    v("dorsum_from_mm", dorsum_from_mm);
    v("dorsum_to_mm", dorsum_to_mm);
    v("dorsum_reference_width_mm", dorsum_reference_width_mm);
    v("min_dorsum_contrast", min_dorsum_contrast);
    v("agree_lateral_deg", agree_lateral_deg);
    v("max_nose_anterior_deg", max_nose_anterior_deg);
  }
};

// Automatic frame for a scan with no known orientation (3dMD), open or
// partial: from 48 starting rotations (the 24 axis assignments of the
// principal axes, and the 24 rotations of a cube) a coarse rigid CPD moves
// each reference onto the scan; poses are ranked by how much of each
// surface lies on the other, the best few are refined point-to-surface,
// and the mid-sagittal plane comes from the scan's own mirror symmetry
// (docs/comparison.md). Section [frame].
struct AutoFrameOptions {
  int coarse_points = 400;  // points per side in the coarse rigid CPD from each start
  // [frame.coarse]: that CPD, with scale. 20 EM iterations per start rank
  // the starts, they need not refine them; no annealing. Its outlier weight
  // 0.2: the CPD moves the reference onto the scan, so scan parts the
  // reference lacks (shoulders, hair) go to the outlier term, and reference
  // parts the scan lacks (an open vault, no face) cost nothing.
  CpdOptions coarse = [] {
    CpdOptions c;
    c.estimate_scale = true;
    c.max_iterations = 20;
    c.tolerance = 1e-6;
    c.outlier_weight = 0.2;
    c.anneal.enabled = false;
    return c;
  }();
  int refine_candidates = 4;                           // best distinct coarse poses refined onto the reference surface
  double distinct_deg = 20.0;                          // poses closer than this are the same candidate
  int refine_points = 3000;                            // scan points in the point-to-surface refinement
  SurfaceRefineOptions refine{.stall_iterations = 3};  // [frame.refine]: that refinement, with scale
  // The refinement alternates with stretching the reference along its own
  // axes (product 1, each factor within 1 +/- max_stretch), so that heads
  // of other proportions fit: another cephalic index, vault height, face.
  int stretch_rounds = 2;
  double max_stretch = 0.2;
  // Every candidate is first refined once without stretch; only this many
  // of the best, and the best pose distinct from the first, go on to the
  // stretch rounds (the others' plain fits already rank them far below).
  int stretch_candidates = 3;
  int overlap_points = 1500;  // points per side when scoring a pose's overlap
  // A point overlaps when it lies within this distance of the other surface
  // (reference mm, after the fitted scale).
  double overlap_distance_mm = 4.0;
  // Coarse poses are ranked with a looser reach: before the reference is
  // stretched, a head of other proportions lies a few mm off it even where
  // the pose is right (a CT infant head with a long neck: at 4 mm the right
  // pose ranked 8th of 48 and was never refined; at 6, 8 and 12 mm the
  // frame came out right from every pose tried).
  double coarse_overlap_distance_mm = 8.0;
  // A refined pose whose scale (scan -> reference) is more than this factor
  // from the ratio of the two surfaces' RMS radii is dropped: the point-to-
  // surface refinement from a wrong start can shrink the scan onto a patch
  // of the reference, where every scan point "overlaps" (score 0.5, fit 0 mm).
  double max_scale_ratio = 3.0;
  // A scan of which less than head_crop_below lies on the fitted reference
  // (shoulders, a torso, a scanner table) is estimated again on its part
  // within head_crop_radius reference RMS radii of the fitted reference's
  // centre; the second estimate is kept when it scores higher. 0 = never.
  double head_crop_below = 0.7;
  double head_crop_radius = 1.6;
  bool refine_symmetry = true;  // mid-sagittal plane from the scan's mirror symmetry
  // [frame.mirror]: the mirror fitted onto the surface itself (rigid CPD,
  // then a robust point-to-surface refinement).
  MirrorPlaneOptions mirror;
  double max_symmetry_correction_deg = 15.0;  // larger corrections are implausible and not applied
  // The correction is applied only when the fitted reference's own plane
  // lies within this of x = const (the generated heads, not a real one).
  double symmetric_reference_deg = 1.0;
  // Confidence: "high" when every high_* limit holds, "medium" for the
  // medium_* ones, else "low". The margin is the overlap score of the best
  // pose minus that of the best pose more than distinct_deg away from it:
  // a small margin means the surface fits two ways (a vault without a face
  // looks much the same reversed).
  double high_fit_median_mm = 2.5;
  double high_symmetry_deg = 5.0;
  double high_margin = 0.03;
  double high_scan_overlap = 0.7;  // share of the scan lying on the reference
  double medium_fit_median_mm = 5.0;
  double medium_symmetry_deg = 15.0;
  double medium_margin = 0.015;
  // [frame.face_cut]: cuts the face off the generated reference head (the
  // face-less reference) and tells which references have a face.
  FaceCutOptions face_cut;
  LandmarkFrameOptions landmarks;  // --input-frame landmarks:FILE
  AnatomyOptions anatomy;

  template <class S>
  void subsections(S& s) {
    s.section("coarse", coarse);
    s.section("refine", refine);
    s.section("mirror", mirror);
    s.section("face_cut", face_cut);
    s.section("landmarks", landmarks);
    s.section("anatomy", anatomy);
  }
  template <class V>
  void visit(V& v) {
    v("coarse_points", coarse_points);
    v("refine_candidates", refine_candidates);
    v("distinct_deg", distinct_deg);
    v("refine_points", refine_points);
    v("stretch_rounds", stretch_rounds);
    v("max_stretch", max_stretch);
    v("stretch_candidates", stretch_candidates);
    v("overlap_points", overlap_points);
    v("overlap_distance_mm", overlap_distance_mm);
    v("coarse_overlap_distance_mm", coarse_overlap_distance_mm);
    v("max_scale_ratio", max_scale_ratio);
    v("head_crop_below", head_crop_below);
    v("head_crop_radius", head_crop_radius);
    v("refine_symmetry", refine_symmetry);
    v("max_symmetry_correction_deg", max_symmetry_correction_deg);
    v("symmetric_reference_deg", symmetric_reference_deg);
    v("high_fit_median_mm", high_fit_median_mm);
    v("high_symmetry_deg", high_symmetry_deg);
    v("high_margin", high_margin);
    v("high_scan_overlap", high_scan_overlap);
    v("medium_fit_median_mm", medium_fit_median_mm);
    v("medium_symmetry_deg", medium_symmetry_deg);
    v("medium_margin", medium_margin);
  }
};
// What the anatomical check found, and how the chosen frame agrees with it
// (AnatomyOptions). Directions are in the estimate's LPS.
struct AnatomyEvidence {
  bool checked = false;            // the check ran (AnatomyOptions::enabled)
  double symmetry_rms_mm = 0.0;    // the symmetry plane's robust residual
  double symmetry_contrast = 0.0;  // the next best plane's residual over it
  bool plane_decisive = false;     // contrast at least min_symmetry_contrast
  double lateral_deg = 0.0;        // the frame's x axis from the plane's normal
  bool nose_found = false;
  double nose_prominence = 0.0;
  double nose_isolation = 0.0;   // its prominence over the best elsewhere on the profile
  double dorsum_contrast = 0.0;  // difference of the sides' depth growth, mm per mm (AnatomyOptions)
  bool dorsum_decisive = false;
  Eigen::Vector3d nose_tip = Eigen::Vector3d::Zero();  // in the estimate's LPS, mm
  double nose_anterior_deg = 0.0;                      // the tip's outward normal from anterior (-y)
  bool agrees = true;                                  // every decisive cue agrees with the frame
  // The best-fitting pose contradicted the anatomy and a pose that agrees
  // with it was taken instead.
  bool overruled_fit = false;
};

struct FrameEstimate {
  Similarity to_lps;  // maps the scan into the reference's LPS frame (scale 1)
  Similarity fit;     // scan -> reference as fitted, with its scale, before the symmetry correction
  int reference = 0;  // index of the reference that fitted best
  // Median distance of the scan to that reference after the refined fit;
  // infinite when more than half the scan lies beyond the reference's open rim.
  double fit_median_mm = 0.0;
  Eigen::Vector3d reference_stretch = Eigen::Vector3d::Ones();  // of the reference along LPS x, y, z to fit
  double scan_overlap = 0.0;       // share of the scan within overlap_distance_mm of the reference
  double reference_overlap = 0.0;  // share of the reference within it of the scan
  double score = 0.0;              // mean of the two overlaps
  double margin = 0.0;             // score minus the best distinct alternative's
  double alternative_deg = 0.0;    // how far that alternative is turned from the chosen pose
  int starts = 0;                  // coarse poses tried
  int implausible_poses = 0;       // refined poses dropped for their scale (max_scale_ratio)
  // Share of the scan's vertices the estimate was made on: 1, or less when
  // it was made again on the head's part (head_crop_below).
  double head_share = 1.0;
  double symmetry_rms_mm = 0.0;          // mirrored scan on its own surface: robust point-to-plane RMS
  double symmetry_correction_deg = 0.0;  // angle of the scan's symmetry plane from x = const after the fit
  bool symmetry_applied = false;         // whether the frame was turned by it (AutoFrameOptions)
  AnatomyEvidence anatomy;
  // "high", "medium" or "low" (check the orientation by eye), by the
  // AutoFrameOptions limits (the symmetry limit on an applied correction);
  // "low" whenever the frame contradicts a decisive anatomical cue.
  std::string confidence;
};
// The bundled infant template's vault (data/infant-template, MIT; a real
// vault cut at the brow, open at the base), decimated to 4128 vertices and
// in LPS (its own RAS axes, x and y negated). A reference of the automatic
// frame: a vault without a face cannot be told front from back by a
// generated head alone (docs/comparison.md).
Mesh bundled_template_vault();

// References are heads in LPS (a head with a face, a vault cut at the brow,
// ...); the one the scan fits best is used.
FrameEstimate estimate_head_frame(const Mesh& scan, const std::vector<const Mesh*>& references_lps,
                                  const AutoFrameOptions& options = {});
FrameEstimate estimate_head_frame(const Mesh& scan, const Mesh& reference_lps, const AutoFrameOptions& options = {});

// Formula 3.10: c in [0, 1] -> RGB in [0, 1]; blue (0), green (0.5), red (1).
Eigen::Vector3d false_color(double c);
// Formula 3.11 with the chosen handling of negative curvature; in [0, 1].
double normalised_curvature(double k, double alpha, NegativeCurvature mode);
// Formula 3.12 for one vertex pair; `floor` bounds the denominator below.
double curvature_difference(double kx, double ky, double beta, DifferenceDenominator mode, double floor);

// Azimuth and elevation (radians) of a unit normal, formula 3.13 as written.
std::pair<double, double> azimuth_elevation(const Eigen::Vector3d& n);

// Weighted histogram of normal directions (3.13): bins[e][a], azimuth
// -180..180 degrees, elevation -90..90 degrees, equal-width bins.
struct NormalHistogram {
  int azimuth_bins = 12, elevation_bins = 12;
  Eigen::MatrixXd weight;  // elevation_bins x azimuth_bins
  // Sum over bins whose centres lie in the azimuth/elevation ranges (degrees).
  [[nodiscard]] double sum(double az_min, double az_max, double el_min, double el_max) const;
};

// Flatness and asymmetry scores of one surface, named and banded as in the
// thesis (histogram in the thesis frame):
//   LAFS azimuth 30..90, RAFS 90..150; LPFS -90..-30, RPFS -150..-90.
// A flatter region concentrates its normals, so its band collects more
// weight; AS = (LAFS - RAFS) / (LAFS + RAFS) (3.14) is negative when the
// patient's left is flatter, as the thesis states; PAS likewise behind.
struct FlatnessScores {
  NormalHistogram histogram;  // in the thesis frame
  double LAFS = 0, RAFS = 0, AS = 0;
  double LPFS = 0, RPFS = 0, PAS = 0;
};

// Flatness by sector volumes: the share of the enclosed volume (cones from
// the centre of the sphere fitted to the surface) whose direction lies in
// each sector: LAFS left anterior, RAFS right anterior, LPFS left posterior,
// RPFS right posterior, each reaching reach_deg from its midline, in the
// sector options' elevation limits. Throws InputError when the
// surface is too flat to fit a sphere. A flattened side holds less volume, so
// AS = (LAFS - RAFS) / (LAFS + RAFS) < 0 when the left is flatter, for any
// flattening profile. `head`: a closed or open surface in the head frame,
// faces outward. The histogram holds the volumes per direction bin (mm^3),
// in `bins`' bins.
FlatnessScores sector_scores(const Mesh& head, const SectorOptions& options = {},
                             const NormalHistogramOptions& bins = {});

// Head frame -> thesis histogram frame (x -> -x, y -> -y, z -> z).
Eigen::Vector3d head_to_thesis_frame(const Eigen::Vector3d& v);

// `normals_head`: #V x 3 unit vertex normals in the head frame; H: mean
// curvature per vertex; `area`: vertex areas (used when area-weighted).
// Each normal weighs c(H) (3.11 with the curvature options' alpha_principal),
// clamped at 0.
FlatnessScores flatness_scores(const MatrixX3d& normals_head, const Eigen::VectorXd& H, const Eigen::VectorXd& area,
                               const NormalHistogramOptions& options = {}, const CurvatureOptions& curvature = {});

// Relative changed surface area (3.15, 3.16) for the four curvatures.
struct ChangedArea {
  std::vector<double> thresholds;
  // ds[t] = {max (k1), min (k2), mean (H), gaussian (K)}
  std::vector<std::array<double, 4>> ds;
};

// Per-vertex curvature differences DC (3.12) of `a` against its partners in
// `b`: partner(i) is the vertex of b corresponding to vertex i of a.
struct CurvatureDifferences {
  Eigen::VectorXd k1, k2, H, K;  // #a.V each, in [0, 1]
};
CurvatureDifferences curvature_differences(const MeshFeatures& a, const MeshFeatures& b, const Eigen::VectorXi& partner,
                                           const CurvatureOptions& options = {});
ChangedArea changed_area(const CurvatureDifferences& dc, const MeshFeatures& a, const CurvatureOptions& options = {});

// ---------------------------------------------------------------------------
// Indices on published reference curves (docs/indices.md)

// Mean of a reference curve by age and sex, linearly interpolated in age.
struct GrowthCurve {
  std::vector<double> age_years, male, female;
  // NaN outside the curve's ages; sex "F" or "M".
  [[nodiscard]] double mean_at(double age_years, const std::string& sex) const;
};
// Parses "Age (years),<index> male,<index> female" rows. Throws InputError
// naming the line for a malformed table or ages that do not ascend.
GrowthCurve parse_growth_curve(const std::string& csv_text, const std::string& source);
GrowthCurve builtin_ci_curve();

// One index placed on its curve for the subject's age and sex.
struct ReferencePlacement {
  bool placed = false;
  std::string reason;  // when not placed: why, and what to pass
  double age_months = 0.0;
  std::string sex;
  double measured = 0.0;         // on the skin surface, as measured
  double bone_equivalent = 0.0;  // converted to the reference's convention
  double reference_mean = 0.0;   // the curve at this age and sex
  double reference_sd = 0.0;
  double z = 0.0;           // (bone_equivalent - mean) / sd
  double percentile = 0.0;  // 100 Phi(z)
};

// The cephalic index of a skin surface (width and length in mm, as in
// HeadIndices) on the CI curve. age_months NaN or sex empty: not placed,
// and the reason says so; nothing is guessed.
ReferencePlacement place_cephalic_index(double width_mm, double length_mm, double age_months, const std::string& sex,
                                        const GrowthCurve& curve, const GrowthReferenceOptions& options = {});

// Clinical head indices, measured in the head frame (docs/indices.md).
struct HeadIndices {
  double plane_height_mm = 0.0;    // head-frame y of the measurement plane
  double cephalic_index = 0.0;     // 100 * max width / max length, above the plane
  double cvai = 0.0;               // 100 * |d1 - d2| / max(d1, d2), diagonals at +-30 degrees
  double diagonal_left_mm = 0.0;   // chord from right-posterior to left-anterior
  double diagonal_right_mm = 0.0;  // chord from left-posterior to right-anterior
  double head_circumference_mm = 0.0;
  double volume_ml = 0.0;  // enclosed above the plane
  double width_mm = 0.0, length_mm = 0.0;
  // An index this surface cannot give is NaN, with the reason here
  // (key: the field's name, e.g. "volume_ml").
  std::map<std::string, std::string> unavailable;
  int holes_filled = 0;          // small holes closed before measuring ([compare.indices.fill_holes])
  double filled_area_mm2 = 0.0;  // their area
};

// `head`: a mesh in the head frame. Holes up to the fill_holes perimeter
// are filled first; the measurement plane is then the axial plane (normal
// +y) of maximum circumference whose section is closed. A partial scan with
// no closed section gets no CI, CVAI, circumference or volume; a vault open
// above the plane gets no volume (HeadIndices::unavailable says why).
HeadIndices head_indices(const Mesh& head, const IndexOptions& options = {});

// The whole comparison of two surfaces in LPS (a: pre-surgery or subject,
// b: post-surgery or reference): b is registered onto a, both go to a's head
// frame (origin a's centroid), features, curvature differences, changed area,
// flatness scores and indices are computed.
// Wall-clock seconds of each stage of compare_surfaces(), both surfaces
// together (a diagnostic: which stage a slow comparison spends its time in).
struct CompareSeconds {
  double decimation = 0.0, registration = 0.0, refine = 0.0, features = 0.0, differences = 0.0, scores = 0.0,
         indices = 0.0;
};

// How well b landed on a, and whether that passes [compare.quality].
struct RegistrationQuality {
  double overlap = 0.0;       // share of b's covered points within overlap_distance_mm of a
  double median_mm = 0.0;     // median distance of those points to a
  Eigen::Index covered = 0;   // b's points whose closest point on a is not on a's rim
  double rotation_deg = 0.0;  // of the registration (rigid and affine: its linear part's rotation)
  double scale = 1.0;         // of the registration
  double rms_mm = 0.0;        // the registration's own rms (a's vertices to their matches)
  bool passed = true;         // by the limits, whether or not the gate is enabled
  std::string failures;       // what failed, with the figures; empty when passed
};
// `a`: the fixed surface; `r`: b registered onto it (r.moved in a's frame).
RegistrationQuality registration_quality(const Mesh& a, const RegistrationResult& r,
                                         const CompareQualityOptions& options = {});

struct Comparison {
  RegistrationResult registration;  // b (moving) onto a (fixed)
  RegistrationQuality quality;      // of that registration
  Mesh a_head, b_head;              // both surfaces in a's head frame, b after registration
  MeshFeatures a_features, b_features;
  CurvatureDifferences dc;  // per vertex of a
  ChangedArea changed;
  FlatnessScores a_scores, b_scores;                // options.flatness_measure
  FlatnessScores a_thesis_scores, b_thesis_scores;  // formula 3.13/3.14 as written, always
  HeadIndices a_indices, b_indices;
  CompareSeconds seconds;
};

// The measures of one head surface that the comparison reports for each
// scan: its indices and its flatness and asymmetry scores
// (options.flatness_measure; the thesis 3.13/3.14 scores always).
struct HeadMeasures {
  HeadIndices indices;
  FlatnessScores scores, thesis_scores;
  double indices_seconds = 0.0, scores_seconds = 0.0;  // wall time of each part
};
// `head`: a surface in the head frame, `features` its own. A partial scan
// (no closed section) has no sector-volume scores: they are NaN and
// indices.unavailable["flatness"] says why.
HeadMeasures measure_head(const Mesh& head, const MeshFeatures& features, const CompareOptions& options = {});
// The same for a surface in LPS (mm), decimated by options.decimation and
// its features computed by options.features, as compare_surfaces treats
// scan a: what an atlas member is measured with.
HeadMeasures measure_head(const Mesh& lps, const CompareOptions& options = {});

// Throws InputError for meshes that are not heads in mm or otherwise
// unusable; its context's role says which surface ("a" or "b").
Comparison compare_surfaces(const Mesh& a_lps, const Mesh& b_lps, const CompareOptions& options = {});

}  // namespace cranio
