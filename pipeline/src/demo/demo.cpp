// `cranio demo`: the project's main job on generated and bundled data: CT
// phantoms written as DICOM and turned into skin surfaces merged into a demo
// atlas, synthetic infant heads with known shape changes, their
// registration and comparison, and the bundled real template. Result lines
// go to run.output as they are ready.
#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <numbers>

#include "outputs.h"

namespace cranio {
namespace {

namespace fs = std::filesystem;

struct Variant {
  const char* name;
  const char* description;
};

// Four kinds of head, cycled when more heads are asked for.
constexpr Variant kVariants[] = {
    {"normal", "symmetric head"},
    {"left_anterior_flat", "left frontal flattening"},
    {"right_posterior_flat", "right posterior flattening, 0.3 mm noise"},
    {"scan_like", "open base, two holes, 0.2 mm noise, random pose (like a 3dMD capture)"},
};

HeadOptions variant_options(const Settings& s, int i) {
  HeadOptions o = s.head;
  o.vertices = s.demo.vertices;
  o.seed = s.demo.seed + i;
  switch (i % 4) {
    case 1:
      o.flatten_region = "left_anterior";
      o.flatten_depth_mm = s.demo.flatten_depth_mm;
      break;
    case 2:
      o.flatten_region = "right_posterior";
      o.flatten_depth_mm = s.demo.flatten_depth_mm;
      o.noise_mm = 0.3;
      break;
    case 3:
      o.open_base = true;
      o.holes = 2;
      o.noise_mm = 0.2;
      o.random_pose = true;
      break;
    default:
      break;
  }
  return o;
}

struct DemoHeads {
  std::optional<HeadResult> normal, flat, scan;
};

DemoHeads write_heads(const fs::path& dir, const Run& run, DemoRun& out) {
  const Settings& s = run.settings;
  DemoHeads heads;
  run.say(strf("%-22s %8s %8s %5s %8s %10s %11s %6s", "head", "vertices", "faces", "comp", "boundary", "area_cm2",
               "volume_ml", "CI"));
  for (int i = 0; i < s.demo.heads; ++i) {
    const Variant& v = kVariants[i % 4];
    const std::string name = std::string(v.name) + (i >= 4 ? "_" + std::to_string(i / 4) : "");
    const HeadResult head = infant_head(variant_options(s, i));
    const MeshInfo mi = mesh_info(head.mesh, s.mesh_info);
    const MeshInfo clean = mesh_info(head.clean, s.mesh_info);
    const Eigen::Vector3d ext = clean.bbox_max - clean.bbox_min;
    const double ci = 100.0 * ext.x() / ext.y();
    write_mesh(head.mesh, dir / (name + ".ply"));
    write_mesh(head.clean, dir / (name + "_clean.vtp"));
    const std::string volume = mi.volume_mm3 ? strf("%.1f", *mi.volume_mm3 / 1000.0) : "open";
    run.say(strf("%-22s %8lld %8lld %5lld %8lld %10.1f %11s %6.1f", name.c_str(), static_cast<long long>(mi.vertices),
                 static_cast<long long>(mi.faces), static_cast<long long>(mi.components),
                 static_cast<long long>(mi.boundary_edges), mi.area_mm2 / 100.0, volume.c_str(), ci));
    out.heads.push_back({name, v.description, mi, ci, dir / (name + ".ply")});
    if (i == 0) heads.normal = head;
    if (i == 1) heads.flat = head;
    if (i == 3) heads.scan = head;
  }
  return heads;
}

// The scan-like capture (random pose, open base, holes, noise) back onto
// the normal head; the pose is known exactly.
DemoRegistration register_scan(const DemoHeads& h, const Run& run) {
  const RegistrationResult r = register_cpd(h.scan->mesh.V, h.normal->clean.V, run.settings.registration);
  const Similarity truth = h.scan->pose.inverse();
  const double rot = Eigen::AngleAxisd(r.similarity.R.transpose() * truth.R).angle() * 180.0 / std::numbers::pi;
  run.say(strf("\nregistration (%s CPD) of scan_like onto normal: %d iterations, %s, %.2f s", mode_name(r.mode).c_str(),
               r.iterations, r.converged ? "converged" : "not converged", r.seconds));
  run.say(strf("  rotation error %.3f deg, scale %.4f (true %.4f), rms %.3f mm", rot, r.similarity.scale, truth.scale,
               r.rms));
  return {r, rot};
}

// Thesis chapter 3: the normal head against the one with left frontal flattening.
DemoComparison compare_heads(const DemoHeads& h, const Run& run) {
  const Comparison c = compare_surfaces(h.normal->clean, h.flat->clean, run.settings.compare);
  run.say(strf("\ncomparison normal vs left_anterior_flat (%s registration, rms %.3f mm):",
               mode_name(c.registration.mode).c_str(), c.registration.rms));
  run.say(strf("  AS %+.4f -> %+.4f (negative: left flatter), CI %.1f -> %.1f, CVAI %.2f -> %.2f", c.a_scores.AS,
               c.b_scores.AS, c.a_indices.cephalic_index, c.b_indices.cephalic_index, c.a_indices.cvai,
               c.b_indices.cvai));
  for (std::size_t t = 0; t < c.changed.thresholds.size(); ++t)
    run.say(strf("  DS(t=%.2f): max %.4f min %.4f mean %.4f gaussian %.4f", c.changed.thresholds[t], c.changed.ds[t][0],
                 c.changed.ds[t][1], c.changed.ds[t][2], c.changed.ds[t][3]));
  return {c.a_scores.AS, c.b_scores.AS, c.changed.ds[0][2]};
}

// Phantom i of the demo. The atlas members (i < ct_phantoms) spread in
// length and width about the configured head; the patient (i ==
// ct_phantoms) is that centre shape, so that its only abnormality is the
// flattening put on it and the deviation map shows the flattening, not a
// head shape outside the population.
CtPhantomOptions phantom_options(const Settings& s, int i) {
  CtPhantomOptions po = s.ct_phantom;
  po.columns = po.rows = 160;
  po.slices = 100;
  po.spacing_mm = {1.1, 1.1, 1.6};
  po.tilt_deg = i == 1 ? 15.0 : 0.0;
  po.seed = s.demo.seed + i;
  const double centre = 0.5 * (s.demo.ct_phantoms - 1);
  const double step = i < s.demo.ct_phantoms ? i - centre : 0.0;
  po.head_length_mm *= 1.0 + 0.03 * step;  // a few sizes and shapes (fractions)
  po.head_width_mm *= 1.0 - 0.015 * step;
  return po;
}

// One phantom: written as DICOM, read back, segmented, checked against the
// analytic skin.
DemoPhantom phantom_surface(const fs::path& dir, int i, const Run& run) {
  const CtPhantomOptions po = phantom_options(run.settings, i);
  const CtPhantom p = ct_phantom(po);
  const std::string name = "ct_phantom_" + std::to_string(i + 1);
  DicomWriteOptions w;
  w.seed = po.seed;
  w.reverse_instance_numbers = i == 1;
  std::error_code ec;
  fs::remove_all(dir / name, ec);
  write_dicom_series(p.hu, (dir / name).string(), w);
  CtSurface cs = ct_to_surface((dir / name).string(), "", run);
  const Mesh& m = cs.surface.mesh;
  std::vector<double> d(static_cast<std::size_t>(m.V.rows()));
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) d[static_cast<std::size_t>(v)] = p.truth.skin_distance(m.V.row(v));
  std::sort(d.begin(), d.end());
  double mean = 0.0;
  for (double x : d) mean += x / static_cast<double>(d.size());
  const double p99 = d[static_cast<std::size_t>(0.99 * static_cast<double>(d.size()))];
  write_mesh(m, dir / (name + "_surface.ply"));
  run.say(strf("%-14s %6.1f %9lld %9lld %12.3f %12.3f %8.2f", name.c_str(), po.tilt_deg,
               static_cast<long long>(m.V.rows()), static_cast<long long>(m.F.rows()), mean, p99, cs.seconds));
  return {std::move(cs), mean, p99};
}

// The phantom surfaces build a demo atlas (bin from the DICOM PatientAge
// and PatientSex); one extra phantom, flattened, is compared against it.
void ct_atlas(const fs::path& dir, const Run& run, DemoRun& out) {
  const Settings& s = run.settings;
  run.say("\nCT phantoms -> outer skin surface (DICOM series written, read back, segmented):");
  run.say(strf("%-14s %6s %9s %9s %12s %12s %8s", "phantom", "tilt", "vertices", "faces", "mean|d|_mm", "p99|d|_mm",
               "seconds"));
  const fs::path store = dir / "atlas_store";
  std::error_code ec;
  fs::remove_all(store, ec);
  init_store(store.string(), s.atlas, false, s.privacy);
  Mesh patient;
  Demographics patient_demographics;
  for (int i = 0; i <= s.demo.ct_phantoms; ++i) {
    out.ct_phantoms.push_back(phantom_surface(dir, i, run));
    CtSurface& cs = out.ct_phantoms.back().surface;
    if (i == s.demo.ct_phantoms) {
      patient = std::move(cs.surface.mesh);  // kept out of the atlas
      patient_demographics = cs.read.demographics;
      continue;
    }
    AddRequest req;
    req.source = "ct_phantom_" + std::to_string(i + 1);
    req.content_hash = scan_content_hash(cs.read.series.files.front(), &cs.read);
    req.age_months = cs.read.demographics.age_months;
    req.sex = cs.read.demographics.sex;
    req.software_version = version();
    add_to_store(store.string(), cs.surface.mesh, req, s.atlas);
    cs.surface.mesh = Mesh{};  // the result keeps the stage reports, not the surfaces
  }
  if (s.demo.ct_phantoms < 1) return;
  const BinSummary bin = list_store(store.string()).front();
  std::string changes;
  for (const MergeMeasures& mm : bin.convergence)
    if (mm.members > 1) changes += strf(" %.3f", mm.d_coordinate);
  run.say(strf("\natlas store %s: bin %s, %d members; merge changes (mm):%s", store.string().c_str(), bin.name.c_str(),
               bin.members, changes.c_str()));
  // The patient: a right-posterior flattening (LPS: -x right, +y posterior).
  const Eigen::Vector3d centre = patient.V.colwise().mean().transpose();
  flatten_patch(patient, centre, Eigen::Vector3d(-1.0, 1.0, 0.3).normalized(), s.demo.patient_flatten_width_deg,
                s.demo.flatten_depth_mm);
  write_mesh(patient, dir / "patient_flattened.ply");
  // The patient through `cranio compare --atlas`, with its report.
  CompareRequest rq;
  rq.a = (dir / "patient_flattened.ply").string();
  rq.atlas_store = store.string();
  rq.bin = bin.name;
  rq.age_months = patient_demographics.age_months;
  rq.sex = patient_demographics.sex;
  rq.out_dir = dir / "patient_report";
  const CompareRun cmp = run_compare(rq, run);
  const AtlasComparison& dev = *cmp.atlas;
  const CoveredRange inside = covered_range(dev.deviation.signed_distance_mm);
  const double peak = inside.min;
  const double lowest_z = covered_range(dev.deviation.z).min;
  run.say(strf(
      "patient (%.0f mm right-posterior flattening) vs atlas: most negative signed distance %.2f mm, lowest z %.1f",
      s.demo.flatten_depth_mm, peak, lowest_z));
  run.say(strf("patient report: %s", (rq.out_dir / "report.html").string().c_str()));
  std::optional<Eigen::Vector3d> most_inside;
  if (inside.argmin >= 0) most_inside = cmp.comparison.b_head.V.row(inside.argmin).transpose();
  out.atlas = DemoAtlas{bin.name, bin.members, peak, lowest_z, most_inside, "patient_report/report.html"};
}

}  // namespace

void to_json(nlohmann::json& j, const DemoRun& r) {
  j = nlohmann::json::object();
  j["output"] = r.output.string();
  for (const DemoHead& h : r.heads) {
    nlohmann::json e = mesh_info_json(h.info);
    e["name"] = h.name;
    e["description"] = h.description;
    e["cephalic_index_clean"] = h.cephalic_index_clean;
    e["file"] = h.file.string();
    j["heads"].push_back(e);
  }
  if (r.registration) {
    j["registration"] = registration_json(r.registration->result);
    j["registration"]["rotation_error_deg"] = r.registration->rotation_error_deg;
  }
  if (r.comparison)
    j["comparison"] = {
        {"AS_a", r.comparison->as_a}, {"AS_b", r.comparison->as_b}, {"DS_mean_0.25", r.comparison->ds_mean_first}};
  for (const DemoPhantom& p : r.ct_phantoms) {
    nlohmann::json e = p.surface;
    e["mean_abs_distance_to_truth_mm"] = p.mean_abs_distance_mm;
    e["p99_abs_distance_to_truth_mm"] = p.p99_abs_distance_mm;
    j["ct_phantoms"].push_back(e);
  }
  if (r.atlas)
    j["atlas"] = {
        {"bin", r.atlas->bin},
        {"members", r.atlas->members},
        {"patient_min_signed_distance_mm", r.atlas->patient_min_signed_distance_mm},
        {"patient_min_z", r.atlas->patient_min_z},
        {"patient_most_inside_head_frame_mm", r.atlas->patient_most_inside_head_frame_mm
                                                  ? nlohmann::json{r.atlas->patient_most_inside_head_frame_mm->x(),
                                                                   r.atlas->patient_most_inside_head_frame_mm->y(),
                                                                   r.atlas->patient_most_inside_head_frame_mm->z()}
                                                  : nlohmann::json(nullptr)},
        {"patient_report", r.atlas->patient_report}};
  if (r.infant_template) j["infant_template"] = mesh_info_json(*r.infant_template);
  j["seconds"] = r.seconds;
}

DemoRun run_demo(const fs::path& dir, const fs::path& shared_data, const Run& run) {
  const auto t0 = std::chrono::steady_clock::now();
  const Settings& s = run.settings;
  if (s.demo.heads < 1 || s.demo.heads > 100) throw ConfigError("heads must be in [1, 100]", {{}, {}, "[demo] heads"});
  require_output_folder(dir, "--out");
  pipeline_detail::make_output_folder(dir);
  std::error_code ec;
  DemoRun out;
  out.output = dir;
  run.say(strf("cranio %s demo: synthetic infant heads -> %s\n", version(), dir.string().c_str()));
  const DemoHeads heads = write_heads(dir, run, out);
  if (heads.normal && heads.scan) out.registration = register_scan(heads, run);
  if (heads.normal && heads.flat) out.comparison = compare_heads(heads, run);
  ct_atlas(dir, run, out);
  // Real data: the bundled infant template, when the shared folder is present.
  const fs::path template_path = shared_data / "infant-template" / "CutExternalHeadSurface.vtp";
  if (fs::exists(template_path, ec)) {
    const MeshInfo mi = mesh_info(read_mesh(template_path), s.mesh_info);
    run.say(strf("\nreal infant template (%s):", template_path.string().c_str()));
    run.say(mesh_info_text(mi));
    out.infant_template = mi;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.seconds = seconds;
  run.say(strf("\nwrote %d heads (PLY as generated, VTP clean) in %.2f s", s.demo.heads, seconds));
  write_text_atomically(dir / "summary.json", nlohmann::json(out).dump(2) + "\n");
  record_config(run, dir);
  return out;
}

}  // namespace cranio
