// `cranio register`: CPD of one surface onto another, the moved surface and
// the correspondence written.
#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

namespace cranio {

RegistrationResult run_register(const RegisterRequest& request, const Run& run) {
  const CpdOptions& options = run.settings.registration;
  require_input_path(request.moving, "moving");
  require_input_path(request.fixed, "fixed");
  require_mesh_output(request.output, "--output");
  require_output_file(request.correspondence_csv, "--correspondence", {".csv"});
  const Mesh moving = read_surface(request.moving, run, {.allow_point_cloud = true}, "moving").mesh;
  const Mesh fixed = read_surface(request.fixed, run, {.allow_point_cloud = true}, "fixed").mesh;
  run.info("registering " + std::to_string(moving.num_vertices()) + " onto " + std::to_string(fixed.num_vertices()) +
           " points (" + mode_name(options.mode) + ")");
  RegistrationResult r;
  try {
    r = register_cpd(moving.V, fixed.V, options);
  } catch (const InputError& e) {
    const std::string& role = e.context().role;
    if (role == "moving") throw with_file(e, request.moving);
    if (role == "fixed") throw with_file(e, request.fixed);
    throw;
  }
  Mesh out = moving;
  out.V = r.moved;
  out.frame = fixed.frame;
  write_mesh(out, request.output);
  if (!request.correspondence_csv.empty()) {
    std::string csv = "fixed_index,moving_index,distance_mm\n";
    for (Eigen::Index n = 0; n < r.correspondence.size(); ++n)
      csv += std::to_string(n) + "," + std::to_string(r.correspondence(n)) + "," + std::to_string(r.match_distance(n)) +
             "\n";
    write_text_atomically(request.correspondence_csv, csv);
  }
  record_config(run, request.output);
  return r;
}

}  // namespace cranio
