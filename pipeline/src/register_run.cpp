// `cranio register`: CPD of one surface onto another, the moved surface and
// the correspondence written.
#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

namespace cranio {

namespace {

// The rigid pose refined point to plane onto the fixed surface: CPD's
// optimum on noisy, differently sampled real scans is no finer than sigma
// (docs/registration.md, "Refinement in cranio register"). The scale stays
// fixed when [registration] estimate_scale does.
void refine(RegisterRun& out, const Mesh& fixed, const Run& run) {
  const CpdOptions& cpd = run.settings.registration;
  SurfaceRefineOptions o = run.settings.registration_refine;
  if (cpd.mode != CpdMode::Rigid || fixed.F.rows() == 0 || o.max_iterations == 0) return;
  o.estimate_scale = o.estimate_scale && cpd.estimate_scale;
  SurfaceRefineResult report;
  out.registration = refine_registration(std::move(out.registration), fixed, o, cpd, &report);
  out.refined = true;
  out.refine_iterations = report.iterations;
  out.refine_rms_mm = report.rms_mm;
}

void write_correspondence(const RegistrationResult& r, const std::filesystem::path& csv_file) {
  std::string csv = "fixed_index,moving_index,distance_mm\n";
  for (Eigen::Index n = 0; n < r.correspondence.size(); ++n)
    csv += std::to_string(n) + "," + std::to_string(r.correspondence(n)) + "," + std::to_string(r.match_distance(n)) +
           "\n";
  write_text_atomically(csv_file, csv);
}

}  // namespace

RegisterRun run_register(const RegisterRequest& request, const Run& run) {
  const CpdOptions& options = run.settings.registration;
  require_input_path(request.moving, "moving");
  require_input_path(request.fixed, "fixed");
  require_mesh_output(request.output, "--output");
  require_output_file(request.correspondence_csv, "--correspondence", {".csv"});
  const Mesh moving = read_surface(request.moving, run, {.allow_point_cloud = true}, "moving").mesh;
  const Mesh fixed = read_surface(request.fixed, run, {.allow_point_cloud = true}, "fixed").mesh;
  run.info("registering " + std::to_string(moving.num_vertices()) + " onto " + std::to_string(fixed.num_vertices()) +
           " points (" + mode_name(options.mode) + ")");
  RegisterRun r;
  try {
    r.registration = register_cpd(moving.V, fixed.V, options);
  } catch (const InputError& e) {
    const std::string& role = e.context().role;
    if (role == "moving") throw with_file(e, request.moving);
    if (role == "fixed") throw with_file(e, request.fixed);
    throw;
  }
  refine(r, fixed, run);
  Mesh out = moving;
  out.V = r.registration.moved;
  out.frame = fixed.frame;
  write_mesh(out, request.output);
  if (!request.correspondence_csv.empty()) write_correspondence(r.registration, request.correspondence_csv);
  record_config(run, request.output);
  return r;
}

nlohmann::json to_json(const RegisterRun& run) {
  nlohmann::json j = registration_json(run.registration);
  j["refined"] = run.refined;
  if (run.refined) {
    j["refine_iterations"] = run.refine_iterations;
    j["refine_rms_mm"] = run.refine_rms_mm;
  }
  return j;
}

}  // namespace cranio
