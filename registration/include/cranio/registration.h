// Coherent Point Drift registration (Myronenko & Song, TPAMI 2010) in three
// modes: rigid with scale (thesis formula 3.1), affine and nonrigid.
//
// Roles (the thesis is ambiguous here; this is the choice, see
// docs/registration.md): the MOVING set Y (M x 3) holds the GMM centroids,
// the FIXED set X (N x 3) is the data. The result maps moving into fixed's
// frame, and the correspondence map (thesis 3.2) gives, for every fixed
// point, the moving point with the largest posterior.
#pragma once

#include <cranio/core/closest_point.h>
#include <cranio/core/mesh.h>

#include <string>
#include <vector>

namespace cranio {

enum class CpdMode { Rigid, Affine, Nonrigid };
enum class InitialAlignment {
  None,           // start from the identity (CPD's own basin: about 70 degrees)
  Centroid,       // translate centroid onto centroid
  PrincipalAxes,  // centroids and principal axes; the sign ambiguity is settled by trying all four proper rotations
};

// [*.anneal]: the sigma floor (docs/registration.md).
struct CpdAnnealOptions {
  // Hold sigma at or above the fixed set's point spacing until EM converges
  // there, then release it. Off reproduces plain CPD.
  bool enabled = true;
  // Finest level: halve the floor this many times, converging at each,
  // before releasing it (0 = release at once) or, with keep, ending there.
  int steps = 3;
  // Rigid and affine, finest level: end at the last halved floor (h^2 / 8
  // with 3 steps) instead of releasing sigma. Released, sigma falls below
  // the point spacing and each moving point locks onto its nearest fixed
  // one: with moving and fixed sampled differently (8k and 9k points) the
  // pose ended 1.03 mm RMS from the truth, kept 0.13 mm, in half the time.
  bool keep = true;

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("steps", steps);
    v("keep", keep);
  }
};

// [*.extrapolation]: longer EM steps.
struct CpdExtrapolationOptions {
  // SQUAREM extrapolation of EM (Varadhan & Roland 2008) in the rigid and
  // affine stages, in place of over-relaxation there (false = over-relaxation).
  bool squarem = true;
  // Adaptive over-relaxed EM: steps stretched by up to overrelax_max while the
  // likelihood improves (1 = plain EM, as in the thesis's CPD).
  double overrelax_max = 8.0;
  double overrelax_growth = 1.5;
  // After the second failed stretch in a row, wait 1, 2, 4, ... up to this
  // many plain EM steps before the next (each failure costs an E-step).
  int overrelax_max_wait = 8;

  template <class V>
  void visit(V& v) {
    v("squarem", squarem);
    v("overrelax_max", overrelax_max);
    v("overrelax_growth", overrelax_growth);
    v("overrelax_max_wait", overrelax_max_wait);
  }
};

// [*.acceleration]: resolution levels and the truncated E-step. With
// enabled = false the E-step is exact and dense, O(N M) per iteration, on
// the full sets.
struct CpdAccelerationOptions {
  bool enabled = true;
  int coarse_points = 1000;        // points per set at the coarsest resolution level
  double level_factor = 4.0;       // growth of the point count from one level to the next
  double coarse_tolerance = 1e-6;  // likelihood tolerance that ends a coarse level
  double truncation = 1e-4;        // Gaussian terms below this factor of the peak are dropped (KD-tree radius search)

  template <class V>
  void visit(V& v) {
    v("enabled", enabled);
    v("coarse_points", coarse_points);
    v("level_factor", level_factor);
    v("coarse_tolerance", coarse_tolerance);
    v("truncation", truncation);
  }
};

// [*.nonrigid]: displacement v(y) = sum_k G(y, c_k) w_k over control points
// c_k, G Gaussian of width beta, penalised by lambda (motion coherence).
// Myronenko's 2 and 3 (the thesis preset) are tuned for a few hundred
// points: with thousands, the data term outweighs the prior and a kernel
// twice the head's radius cannot follow 30-50 mm regional shape changes.
struct CpdNonrigidOptions {
  double beta = 1.0;           // kernel width, in units of the data's RMS radius after normalisation
  double lambda = 30.0;        // regularisation weight (Myronenko's lambda)
  int control_points = 200;    // rank of the kernel approximation (farthest-point control points)
  bool rigid_prealign = true;  // run rigid CPD first, so that rotation is not absorbed into the deformation
  // With the pre-alignment: the deformation has no net translation or
  // rotation over the moving points (and no net scale when estimate_scale),
  // so the pose stays with the rigid stage and the field cannot turn or slide
  // the surface as a whole, which the surface alone does not pin down
  // (docs/registration.md). false = Myronenko's unconstrained field.
  bool similarity_free_deformation = true;
  // The rigid pre-alignment uses at most this many points per set (a seeded
  // subsample; 0 = all). On a deformed pair sigma stays at the deformation's
  // size, and full-resolution rigid E-steps then cost about 1 s each at 80k
  // points, for a pose the nonrigid stage refines anyway.
  int prealign_points = 20000;
  // Cost of sliding: the tangential part of each displacement costs
  // sliding_penalty times a misfit of the same size. The surface does not
  // say where along itself a point belongs, and the smooth-field prior alone
  // lets near-symmetric vaults twist by millimetres (docs/registration.md).
  // 0 = Myronenko's prior only.
  double sliding_penalty = 1.0;
  // The nonrigid stage (not its pre-alignment) also stops when, in one
  // iteration, the moved points change by less than this fraction of sigma
  // (RMS) and sigma^2 by less than this fraction; later EM steps mostly
  // slide points along the surface. 2e-2 (default) halves the finest
  // level's iterations at the same accuracy (docs/registration.md). 0 = off.
  double tolerance = 2e-2;

  template <class V>
  void visit(V& v) {
    v("beta", beta);
    v("lambda", lambda);
    v("control_points", control_points);
    v("rigid_prealign", rigid_prealign);
    v("similarity_free_deformation", similarity_free_deformation);
    v("prealign_points", prealign_points);
    v("sliding_penalty", sliding_penalty);
    v("tolerance", tolerance);
  }
};

// Coherent Point Drift; every node that registers ([registration],
// [compare.registration], [frame.coarse], ...) is one of these, with its
// four subsections.
struct CpdOptions {
  CpdMode mode = CpdMode::Rigid;
  bool estimate_scale = true;   // rigid: estimate s in s R y + t (thesis: yes)
  double outlier_weight = 0.1;  // w in [0, 1): weight of the uniform outlier component
  int max_iterations = 200;     // EM iterations per resolution level (thesis: 200)
  double tolerance = 1e-8;      // stop when the negative log-likelihood changes less than this, relative (thesis: 1e-8)
  double parameter_tolerance = 1e-10;  // ... or when the transform changes less than this (normalised units)
  InitialAlignment initial_alignment = InitialAlignment::None;
  // Rigid and affine: EM at the coarsest level from this many starts (the
  // given one, then +-start_angle_deg about the fixed set's x, y, z axes in
  // turn, at most 7); the lowest negative log-likelihood continues. For
  // partial surfaces whose pose is weakly determined; each start costs a
  // coarse level (rigid 8k: 0.3 s with 1, 1.8 s with 7).
  int starts = 1;
  double start_angle_deg = 45.0;
  // Rigid/affine: the transform is fitted on seeded subsets of at most this
  // many points per set and then applied to every moving point (0 = all).
  // For callers that refine the pose afterwards on the whole surface
  // (compare: [compare.refine]); CPD's own optimum is no finer than sigma.
  int linear_points = 0;
  int seed = 1;                             // subsampling for the coarse levels and the subsets
  bool posterior_points = false;            // also return the posterior-weighted point for each fixed point
  CpdAnnealOptions anneal{};                // [*.anneal]
  CpdExtrapolationOptions extrapolation{};  // [*.extrapolation]
  CpdAccelerationOptions acceleration{};    // [*.acceleration]
  CpdNonrigidOptions nonrigid{};            // [*.nonrigid]

  template <class V>
  void visit(V& v) {
    v.choice("mode", mode, {{"rigid", CpdMode::Rigid}, {"affine", CpdMode::Affine}, {"nonrigid", CpdMode::Nonrigid}});
    v("estimate_scale", estimate_scale);
    v("outlier_weight", outlier_weight);
    v("max_iterations", max_iterations);
    v("tolerance", tolerance);
    v("parameter_tolerance", parameter_tolerance);
    v.choice("initial_alignment", initial_alignment,
             {{"none", InitialAlignment::None},
              {"centroid", InitialAlignment::Centroid},
              {"principal_axes", InitialAlignment::PrincipalAxes}});
    v("starts", starts);
    v("start_angle_deg", start_angle_deg);
    v("linear_points", linear_points);
    v("seed", seed);
    v("posterior_points", posterior_points);
  }
  template <class S>
  void subsections(S& s) {
    s.section("anneal", anneal);
    s.section("extrapolation", extrapolation);
    s.section("acceleration", acceleration);
    s.section("nonrigid", nonrigid);
  }
};

// Diagnostics of one EM run at one resolution level.
struct CpdLevel {
  std::string stage;  // "rigid", "affine" or "nonrigid"
  Eigen::Index fixed_points = 0, moving_points = 0;
  int iterations = 0;
  double sigma2 = 0.0;  // at the end of the level, mm^2
  double seconds = 0.0;
  std::string stop_reason;
};

// The outcome of one registration. A run that hits max_iterations is not an
// error: `converged` is false and `stop_reason` says why.
struct RegistrationResult {
  CpdMode mode = CpdMode::Rigid;
  Eigen::Matrix4d transform =
      Eigen::Matrix4d::Identity();  // linear part moving -> fixed (for nonrigid: the prealignment)
  Similarity similarity;            // rigid: s, R, t of transform
  MatrixX3d moved;                  // #moving x 3: moving points in fixed's frame, deformation included
  double sigma2 = 0.0;              // final GMM variance, mm^2
  int iterations = 0;               // EM iterations, all levels and stages
  bool converged = false;
  std::string stop_reason;
  double seconds = 0.0;
  double rms = 0.0;                // RMS of match_distance, mm
  Eigen::VectorXi correspondence;  // #fixed: index of the moving point matched to each fixed point
  Eigen::VectorXd match_distance;  // #fixed: distance from each fixed point to its matched moved point, mm
  MatrixX3d posterior_points;      // #fixed x 3 when requested: sum_m P(m|x_n) T(y_m) / sum_m P(m|x_n)
  std::vector<CpdLevel> levels;    // coarse to fine, per stage
};

// Registers `moving` onto `fixed` (both #points x 3, mm). Throws InputError
// for empty sets, fewer than 4 points, NaN/Inf coordinates, zero spread, or
// invalid options.
RegistrationResult register_cpd(const MatrixX3d& moving, const MatrixX3d& fixed, const CpdOptions& options = {});

std::string mode_name(CpdMode mode);

// ---------------------------------------------------------------------------
// Point-to-surface refinement of a similarity (docs/registration.md).
//
// CPD's optimum depends a little on where it starts (a GMM with sigma held
// near the point spacing): from two poses of one head it can differ by a
// few tenths of a degree, which a deviation map reads as shape. This step
// minimises sum_j w_j ((q_j - x_j) . n_j)^2 over a similarity, q_j the
// closest point of the target surface to moved point x_j and n_j the
// target's face normal there: points beyond an open rim of the target are
// left out, and Huber weights w_j keep a real local deformity (a
// flattening) from pulling the pose. From any start near the optimum it
// ends at the same pose.
struct SurfaceRefineOptions {
  int max_iterations = 30;  // 0: off
  // Stops when no point moves further than this along the normal in an
  // iteration. Below about 0.005 mm the closest points jitter between faces
  // of the tessellation and the steps do not shrink further.
  double tolerance_mm = 0.01;
  double huber_k = 1.345;  // Huber threshold, in robust (MAD) sigmas of the residuals
  // > 0: once the Huber fit has converged, Tukey's biweight with this
  // threshold (robust sigmas) takes over: a Huber weight still lets a
  // deformity pull with a bounded force (a 4 mm flattening: 0.36 degrees
  // at 80k), the biweight gives points beyond the threshold none. 0: Huber
  // alone.
  double tukey_c = 0.0;
  bool estimate_scale = true;  // similarity (true) or rigid
  int closest_point_candidates = 6;
  // > 0: a phase also ends when its RMS residual has not fallen below its
  // best by stall_mm for this many iterations in a row. A pose that fits
  // poorly (a wrong candidate, another head's shape) slides along a flat
  // optimum with steps of 0.05-0.5 mm that never reach tolerance_mm, and
  // would otherwise run all max_iterations. 0: off.
  int stall_iterations = 0;
  double stall_mm = 0.005;

  template <class V>
  void visit(V& v) {
    v("max_iterations", max_iterations);
    v("tolerance_mm", tolerance_mm);
    v("huber_k", huber_k);
    v("tukey_c", tukey_c);
    v("estimate_scale", estimate_scale);
    v("closest_point_candidates", closest_point_candidates);
    v("stall_iterations", stall_iterations);
    v("stall_mm", stall_mm);
  }
};

struct SurfaceRefineResult {
  MatrixX3d moved;        // #moving x 3, in the target's frame
  Similarity similarity;  // moving (as given) -> moved
  int iterations = 0;
  bool converged = false;  // the steps fell below tolerance_mm
  bool stalled = false;    // ended by the stall rule instead
  double rms_mm = 0.0;     // RMS point-to-plane residual over the points used, mm
  Eigen::Index used = 0;   // points with a closest point inside the target
};

// `moving`: #points x 3 already roughly on `target` (mm, the target's frame).
// Throws InputError for a target without faces or invalid options.
SurfaceRefineResult refine_onto_surface(const MatrixX3d& moving, const Mesh& target,
                                        const SurfaceRefineOptions& options = {});
// The same with the target's closest-point search built already (it must
// have been built on `target`), for callers that query the target again.
SurfaceRefineResult refine_onto_surface(const MatrixX3d& moving, const Mesh& target, const ClosestPoint& closest,
                                        const SurfaceRefineOptions& options = {});

// A registration onto `fixed` (its vertices were the fixed set) refined by
// refine_onto_surface: moved, similarity and transform take the refinement,
// and the correspondence, match distances and rms (with posterior points
// when `cpd` asks for them) are recomputed. options.max_iterations = 0
// returns it unchanged. `report`, when given, receives the refinement's
// diagnostics (its moved points too). Throws what refine_onto_surface throws.
RegistrationResult refine_registration(RegistrationResult registration, const Mesh& fixed,
                                       const SurfaceRefineOptions& options = {}, const CpdOptions& cpd = {},
                                       SurfaceRefineResult* report = nullptr);

// Mirror-symmetry (mid-sagittal) plane of a surface roughly in LPS (mm),
// within about 20 degrees: the surface is mirrored about x = its centre's x
// and the mirror fitted onto the surface itself, rigid CPD of a sample, then
// point-to-surface refinement, robust so that an asymmetry (a flattening)
// does not pull it. R * S of the fit is a reflection whose -1 eigenvector is
// the plane's normal.
struct MirrorPlaneOptions {
  int cpd_points = 2000;     // mirrored points in the coarse rigid CPD
  int refine_points = 8000;  // mirrored points refined onto the surface
  // [<section>.cpd]: the coarse fit; rigid, as a mirror image has the size of the surface.
  CpdOptions cpd = [] {
    CpdOptions c;
    c.estimate_scale = false;
    return c;
  }();
  // [<section>.refine]: rigid, Huber then Tukey's biweight, so that an
  // asymmetry (a flattening) does not pull the plane.
  SurfaceRefineOptions refine = [] {
    SurfaceRefineOptions r;
    r.estimate_scale = false;
    r.tukey_c = 4.685;
    return r;
  }();

  template <class S>
  void subsections(S& s) {
    s.section("cpd", cpd);
    s.section("refine", refine);
  }
  template <class V>
  void visit(V& v) {
    v("cpd_points", cpd_points);
    v("refine_points", refine_points);
  }
};
struct MirrorPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();      // unit, x >= 0
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       // of the surface points
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();  // on the plane: half-way from centre to its mirror
  double rms_mm = 0.0;  // point-to-plane residual of the mirrored points on the surface
};
// Throws what refine_onto_surface throws (a surface without faces).
MirrorPlane mirror_plane(const Mesh& head, const MirrorPlaneOptions& options = {});

}  // namespace cranio
