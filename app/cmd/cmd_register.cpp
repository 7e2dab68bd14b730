// `cranio register <moving> <fixed> -o moved.ply`: CPD registration.
#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

void add_register_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("register", "Register a moving surface onto a fixed one (Coherent Point Drift)");
  struct Args {
    RegisterRequest rq;
    std::string output, correspondence;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("moving", a->rq.moving, "Surface to move (GMM centroids)")->required();
  cmd->add_option("fixed", a->rq.fixed, "Surface to move onto (data)")->required();
  cmd->add_option("-o,--output", a->output, "Moved surface (any writable mesh format)")->required();
  add_setting<std::string>(cmd, context, "--mode", "rigid, affine or nonrigid (sets [registration] mode)",
                           [](Settings& s, const std::string& mode) {
                             s.registration.mode = mode == "affine"     ? CpdMode::Affine
                                                   : mode == "nonrigid" ? CpdMode::Nonrigid
                                                                        : CpdMode::Rigid;
                           })
      ->check(CLI::IsMember({"rigid", "affine", "nonrigid"}));
  add_setting<int>(cmd, context, "--starts",
                   "Rigid/affine: coarse-level starts, 1-7 (the given pose, then +-45 deg about x, y, z); for partial "
                   "surfaces (sets [registration] starts)",
                   [](Settings& s, const int& starts) { s.registration.starts = starts; })
      ->check(CLI::Range(1, 7));
  cmd->add_option("--correspondence", a->correspondence,
                  "CSV with, for each fixed vertex, the matched moving vertex and the distance (mm)");
  add_units_option(cmd, context);
  cmd->callback([&context, a] {
    a->rq.output = a->output;
    a->rq.correspondence_csv = a->correspondence;
    const RegisterRun run = run_register(a->rq, context.run());
    const RegistrationResult& r = run.registration;
    std::printf("%s -> %s: %s, %d iterations, %s (%s), rms %.4f mm, sigma2 %.4g mm^2, %.2f s\n", a->rq.moving.c_str(),
                a->rq.fixed.c_str(), mode_name(r.mode).c_str(), r.iterations,
                r.converged ? "converged" : "NOT converged", r.stop_reason.c_str(), r.rms, r.sigma2, r.seconds);
    if (run.refined)
      std::printf("refined onto the fixed surface: %d iterations, %.4f mm RMS point to plane\n", run.refine_iterations,
                  run.refine_rms_mm);
    context.write_summary(to_json(run));
  });
}

}  // namespace cranio::app
