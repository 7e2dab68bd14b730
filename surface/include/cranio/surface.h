// The surface stage: from a head mask to the outer skin surface (thesis
// section 4.2: iso-surface, cleanup, outer shell, smoothing, decimation),
// and per-vertex differential features of a surface (section 3.4).
//
// All quantities are in mm (areas mm^2, curvatures 1/mm and 1/mm^2) in the
// mesh's own frame. Curvature sign: convex with outward normals is
// positive (docs/conventions.md), k1 >= k2.
#pragma once

#include <cranio/core/mesh.h>
#include <cranio/core/volume.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cranio {

enum class CurvatureMethod {
  Jet,      // weighted polynomial ("jet") fit over a neighbourhood: robust to scan noise (default)
  OneRing,  // Meyer et al. 2003 discrete operators on the one-ring: cotangent mean curvature, angle deficit
};

struct FeatureOptions {
  bool area_weighted_normals = false;  // false: thesis 3.8, the plain mean of incident face normals
  CurvatureMethod curvature = CurvatureMethod::Jet;
  int jet_degree = 4;          // polynomial degree of the height-field fit, 2..4
  int jet_neighbours = 300;    // nearest vertices used by each fit (when jet_radius_mm = 0)
  double jet_radius_mm = 0.0;  // > 0: use every vertex within this distance instead
  // Neighbours whose normal is more than acos(jet_normal_cos) (37 degrees)
  // from the vertex's are left out: this shrinks the fit where the surface
  // turns fast (the torus tube, ears), keeping bias low while flat regions
  // average over all 300 points against noise. Measured in docs/features.md.
  double jet_normal_cos = 0.8;

  template <class V>
  void visit(V& v) {
    v("area_weighted_normals", area_weighted_normals);
    v.choice("curvature", curvature, {{"jet", CurvatureMethod::Jet}, {"one_ring", CurvatureMethod::OneRing}});
    v("jet_degree", jet_degree);
    v("jet_neighbours", jet_neighbours);
    v("jet_radius_mm", jet_radius_mm);
    v("jet_normal_cos", jet_normal_cos);
  }
};

// Per-vertex features.
//   face_normals   #F x 3 unit normals (thesis 3.7), zero rows for degenerate faces
//   vertex_normals #V x 3 unit normals (thesis 3.8, or area-weighted)
//   vertex_area    #V     one third of the incident face areas (thesis 3.9)
//   k1, k2, H, K   #V     principal, mean and Gaussian curvature
struct MeshFeatures {
  MatrixX3d face_normals;
  MatrixX3d vertex_normals;
  Eigen::VectorXd vertex_area;
  Eigen::VectorXd k1, k2, H, K;
  double total_area_mm2 = 0.0;
};

// Throws InputError for meshes without faces or with fewer than
// jet_neighbours vertices (jet method).
MeshFeatures compute_features(const Mesh& mesh, const FeatureOptions& options = {});

// Stores the features as per-vertex arrays "Normals", "area", "k1", "k2",
// "H", "K" (the names of VTP outputs and `cranio features`).
void attach_features(Mesh& mesh, const MeshFeatures& features);

// ---------------------------------------------------------------------------
// CT -> outer skin surface. Meshes are in patient LPS mm (Frame::Lps) with
// outward normals (counter-clockwise faces seen from outside).

enum class IsoSource {
  Greyscale,  // iso-surface of the values inside the (dilated) mask: sub-voxel accurate (default)
  Mask,       // iso-surface 0.5 of the binary mask, as the thesis's DeVIDE pipeline did
};

struct IsoSurfaceOptions {
  IsoSource source = IsoSource::Greyscale;
  // Greyscale iso-value = the mask's lower threshold + this offset (volume
  // units). Non-integer, so that it never equals an integer HU voxel.
  double iso_offset = 0.5;

  template <class V>
  void visit(V& v) {
    v.choice("source", source, {{"greyscale", IsoSource::Greyscale}, {"mask", IsoSource::Mask}});
    v("iso_offset", iso_offset);
  }
};

struct CleanupOptions {
  bool keep_largest_component = true;  // else: drop components below min_component_fraction of the faces
  double min_component_fraction = 0.01;
  bool remove_degenerate_faces = true;  // zero-area and repeated-vertex faces
  bool repair_non_manifold = true;      // split non-manifold vertices, drop faces on non-manifold edges

  template <class V>
  void visit(V& v) {
    v("keep_largest_component", keep_largest_component);
    v("min_component_fraction", min_component_fraction);
    v("remove_degenerate_faces", remove_degenerate_faces);
    v("repair_non_manifold", repair_non_manifold);
  }
};

// Thesis: MeshLab's ambient occlusion, then keeping the bright faces.
struct OuterShellOptions {
  bool enabled = true;
  int directions = 16;          // well-distributed (spherical Fibonacci) ray directions
  double min_visibility = 0.5;  // tau: kept faces see the outside along at least this share of their front directions
  // Rejected regions no deeper than this (mm from the kept surface) are put
  // back: creases and shallow dimples are real skin, not inner layers.
  double readmit_depth_mm = 3.0;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("directions", directions);
    v("min_visibility", min_visibility);
    v("readmit_depth_mm", readmit_depth_mm);
  }
};

enum class SmoothingMethod {
  None,
  WindowedSinc,  // VTK's windowed-sinc filter: the thesis's WsMeshSmooth; little shrinkage (default)
  Laplacian,     // umbrella operator; shrinks
  Taubin,        // lambda/mu Laplacian pairs: no shrinkage
};

struct SmoothingOptions {
  SmoothingMethod method = SmoothingMethod::WindowedSinc;
  int iterations = 20;
  double pass_band = 0.1;  // windowed sinc, 0..2: lower smooths more
  double lambda = 0.5;     // Laplacian / Taubin step
  double mu = -0.53;       // Taubin inflation step (|mu| > lambda)

  template <class V>
  void visit(V& v) {
    v.choice("method", method,
             {{"none", SmoothingMethod::None},
              {"windowed_sinc", SmoothingMethod::WindowedSinc},
              {"laplacian", SmoothingMethod::Laplacian},
              {"taubin", SmoothingMethod::Taubin}});
    v("iterations", iterations);
    v("pass_band", pass_band);
    v("lambda", lambda);
    v("mu", mu);
  }
};

struct DecimationOptions {
  int target_vertices = 0;  // 0: keep full resolution. The thesis used about 8000.
  int target_faces = 0;     // > 0: a face count instead (wins over target_vertices)
  double max_error = 0.05;  // bound on the collapse error relative to the mesh extent
  // The CGAL repair after the collapse splits the few pinched edges left;
  // it drops the fragments the split leaves behind below this share of the
  // faces (and nothing larger: no component is dropped for being small).
  double repair_min_fragment = 0.001;

  template <class V>
  void visit(V& v) {
    v("target_vertices", target_vertices);
    v("target_faces", target_faces);
    v("max_error", max_error);
    v("repair_min_fragment", repair_min_fragment);
  }
};
inline DecimationOptions decimated_to(int target_vertices) {
  DecimationOptions d;
  d.target_vertices = target_vertices;
  return d;
}

// One row of the per-stage report.
struct StageReport {
  std::string stage;
  long long faces_after = 0;
  long long faces_removed = 0;
  double seconds = 0.0;
};

struct CleanupReport {
  long long degenerate_faces_removed = 0;
  long long non_manifold_vertices_split = 0;
  long long non_manifold_faces_removed = 0;
  long long components_removed = 0;
  long long component_faces_removed = 0;
  long long isolated_vertices_removed = 0;
  // False when the mesh was already a clean oriented manifold, so that only
  // the component rule and the isolated vertices applied (CGAL's soup
  // repair was not needed).
  bool repaired = true;
};

struct OuterShellReport {
  long long faces_rejected = 0;      // below min_visibility
  long long faces_readmitted = 0;    // shallow rejected regions put back
  long long faces_disconnected = 0;  // kept by visibility but not in the largest component
  long long rays = 0;
};

// Iso-surface by flying edges (VTK) in the volume's index space, mapped to
// LPS through origin, direction and spacing (exact for oblique and sheared
// grids). `mask` (#voxels of `volume`, 0/1) gates the greyscale source:
// values outside the mask dilated by two voxels are set to the volume
// minimum, so the table and noise yield no faces.
Mesh iso_surface(const Volume& volume, const std::vector<std::uint8_t>& mask, double iso_value,
                 const IsoSurfaceOptions& options = {});

Mesh cleanup_mesh(const Mesh& mesh, const CleanupOptions& options = {}, CleanupReport* report = nullptr);

// Outer shell by per-face visibility (Embree 3 ray casting). The mesh must be
// consistently oriented; faces are then kept by visibility and the largest
// component of them returned.
Mesh outer_shell(const Mesh& mesh, const OuterShellOptions& options = {}, OuterShellReport* report = nullptr);

Mesh smooth_mesh(const Mesh& mesh, const SmoothingOptions& options = {});

// Quadric-error edge collapse (meshoptimizer) to a target vertex count.
Mesh decimate_mesh(const Mesh& mesh, const DecimationOptions& options = {});
// The checks decimate_mesh makes of its options before it looks at a mesh
// (targets not negative, max_error positive, repair_min_fragment in [0, 1]),
// for callers that validate a settings node before a run; `section` names
// the node in the error ("[report.html.decimation]"). Throws ConfigError.
void check_decimation_options(const DecimationOptions& options, const std::string& section = "[decimation]");

// Flips every face when the mesh's normals point inward: judged by the sign
// of the volume the faces enclose round the centroid where that is
// decisive (closed heads, heads open at the neck, faces), else at the vertex
// farthest from the centroid (a point of the outer hull).
void orient_outward(Mesh& mesh);

struct HeadSurfaceOptions {
  IsoSurfaceOptions iso;
  CleanupOptions cleanup;
  OuterShellOptions outer_shell;
  SmoothingOptions smoothing;
  DecimationOptions decimation;
};

struct HeadSurface {
  Mesh mesh;  // Frame::Lps, mm
  double iso_value = 0.0;
  std::vector<StageReport> stages;  // iso_surface, cleanup, outer_shell, smoothing, decimation, final_cleanup
  CleanupReport cleanup;
  OuterShellReport outer_shell;
};

// The whole chain on a cropped volume and its head mask (see
// cranio/segmentation.h). `lower_threshold` is the mask's, in volume units.
HeadSurface extract_head_surface(const Volume& volume, const std::vector<std::uint8_t>& mask, double lower_threshold,
                                 const HeadSurfaceOptions& options = {});

// ---------------------------------------------------------------------------
// Mesh repair and editing (`cranio mesh ...`). Colours and per-vertex arrays
// are carried to the output: unchanged vertices keep theirs, new vertices
// get interpolated values.

// Hole filling (Liepa 2003): every boundary loop no longer than
// max_perimeter_mm is closed by a minimum-area triangulation, refined to
// the loop's edge length and faired so that the patch continues the
// surrounding curvature. Longer loops, such as the open base of a scan,
// stay open. Section [mesh.fill_holes].
struct HoleFillingOptions {
  double max_perimeter_mm = 100.0;  // holes with a longer boundary are left open
  bool fair = true;                 // false: the flat minimum-area patch, refined but not moved
  // Interior patch edges longer than this multiple of the loop's mean edge
  // length are split.
  double split_ratio = 1.33;
  int max_refine_rounds = 40;

  template <class V>
  void visit(V& v) {
    v("max_perimeter_mm", max_perimeter_mm);
    v("fair", fair);
    v("split_ratio", split_ratio);
    v("max_refine_rounds", max_refine_rounds);
  }
};

struct HoleFillingReport {
  int holes_found = 0;   // boundary loops
  int holes_filled = 0;  // loops within max_perimeter_mm
  long long vertices_added = 0;
  long long faces_added = 0;
  double filled_area_mm2 = 0.0;
  std::vector<double> open_perimeters_mm;  // loops left open, longest first
};

// The mesh must be edge-manifold and consistently oriented (cleanup_mesh).
// The input's vertices and faces come first in the output, in their order.
Mesh fill_holes(const Mesh& mesh, const HoleFillingOptions& options = {}, HoleFillingReport* report = nullptr);

// The part of the mesh on the side (x - point) . normal >= 0, with the faces
// crossing the plane cut exactly at it (new vertices on the cut edges).
Mesh crop_by_plane(const Mesh& mesh, const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

// The faces whose three vertices lie within `radius` of `centre` (mesh
// units), uncut, with the vertices they use; colours and arrays follow.
Mesh faces_within_ball(const Mesh& mesh, const Eigen::Vector3d& centre, double radius);

// The face cut of stored surfaces (privacy: docs/conventions.md, "Privacy";
// the method: docs/atlas.md, "Face cut"). A head roughly in LPS (+x left,
// +y posterior, +z up; mm) loses everything below a plane through its
// nasion, so that the eyes, nose, mouth and chin go while the forehead and
// the occiput stay. The plane is placed by the head's own profile, not the
// mesh's axes: the profile is the mesh cut by its mid-sagittal plane.
// Scanning it down from the vertex finds the brow (the forehead's most
// anterior point, then a dip, then the rise of the nose). The bridge is the
// profile's convex hull edge across that dip, from the forehead to the nose
// within bridge_radius_mm; the nasion is the profile's deepest point behind
// it. Both are properties of the profile's shape, so they do not move with
// the pose. The head's vertical is the bridge turned forwards by
// bridge_angle_deg, and the plane descends from the nasion towards the back
// by tilt_deg from the horizontal. A head whose profile never rises again
// after the forehead (a vault already cut, a phantom without a face) is
// returned whole (status NoFace); one with a nose-like rise but no brow in
// the top max_glabella_depth_fraction of its height is NoBrow, also uncut.
// Sections [atlas.face_cut] and [frame.face_cut].
struct FaceCutOptions {
  double bin_mm = 2.0;                       // profile step, top down
  double dip_mm = 2.0;                       // the profile must fall this far below the glabella ...
  double rise_mm = 4.0;                      // ... and rise this far again (the nose) to be a face
  double offset_mm = 0.0;                    // the plane passes this far above the nasion
  double tilt_deg = 10.0;                    // descent of the plane towards the back, from the horizontal
  double max_glabella_depth_fraction = 0.6;  // the glabella is searched in the top fraction of the height
  double bridge_radius_mm = 50.0;            // the bridge's ends are searched within this distance of the dip
  double bridge_angle_deg = 15.0;            // the head's vertical from the bridge, turned forwards (crown anterior)
  // [<section>.cleanup] after the cut: keeps the vault's component, so that
  // pieces the plane cuts off (an ear lobe, the chin's tip) go.
  CleanupOptions cleanup;

  template <class S>
  void subsections(S& s) {
    s.section("cleanup", cleanup);
  }
  template <class V>
  void visit(V& v) {
    v("bin_mm", bin_mm);
    v("dip_mm", dip_mm);
    v("rise_mm", rise_mm);
    v("offset_mm", offset_mm);
    v("tilt_deg", tilt_deg);
    v("max_glabella_depth_fraction", max_glabella_depth_fraction);
    v("bridge_radius_mm", bridge_radius_mm);
    v("bridge_angle_deg", bridge_angle_deg);
  }
};
// The plane the profile is taken in (a mirror-symmetry plane, mesh frame).
struct SagittalPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, towards patient left
};
enum class FaceCutStatus {
  Cut,     // nasion found, the face cut off
  NoFace,  // the profile has no nose: returned whole
  NoBrow,  // a nose-like rise but no brow where it should be: returned whole
};
struct FaceCut {
  Mesh mesh;  // the cut head (the input unless status is Cut)
  FaceCutStatus status = FaceCutStatus::NoFace;
  bool face_found = false;      // status == Cut
  std::string reason;           // why nothing was cut, for the user
  bool in_given_plane = false;  // the profile was taken in `mid_plane` (else x = the bounding box's centre)
  Eigen::Vector3d glabella = Eigen::Vector3d::Zero(), nasion = Eigen::Vector3d::Zero();           // mesh frame, mm
  Eigen::Vector3d bridge_top = Eigen::Vector3d::Zero(), bridge_bottom = Eigen::Vector3d::Zero();  // forehead, nose
  double nasion_depth_mm = 0.0;                                                                   // behind the bridge
  Eigen::Vector3d superior = Eigen::Vector3d::UnitZ(), posterior = Eigen::Vector3d::UnitY();      // the head's axes
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero(), plane_normal = Eigen::Vector3d::Zero();  // kept side: +normal
  double removed_area_mm2 = 0.0;
};
// Without `mid_plane`, the profile is taken in the plane x = the centre of
// the bounding box (a head exactly in LPS, such as a generated reference).
FaceCut face_cut(const Mesh& head_lps, const FaceCutOptions& options = {},
                 const std::optional<SagittalPlane>& mid_plane = std::nullopt);

// Boundary loops of an edge-manifold mesh, as vertex cycles in the faces'
// orientation, and their lengths in mm.
struct BoundaryLoop {
  std::vector<int> vertices;
  double perimeter_mm = 0.0;
};
std::vector<BoundaryLoop> boundary_loops(const Mesh& mesh);

// Copies colours and per-vertex arrays from `from` onto the vertices of `to`
// that lie exactly at a vertex of `from` (cleanup and decimation keep
// positions); other vertices get the nearest vertex's values. Arrays named
// in `drop` are not copied.
void carry_vertex_attributes(const Mesh& from, Mesh& to, const std::vector<std::string>& drop = {});

}  // namespace cranio
