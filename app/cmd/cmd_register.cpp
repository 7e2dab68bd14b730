// `cranio register <moving> <fixed> -o moved.ply`: CPD registration.
#include <cranio/core.h>
#include <cranio/registration.h>

#include <cstdio>
#include <memory>

#include "commands.h"

namespace cranio::app {

nlohmann::json registration_json(const RegistrationResult& r) {
  nlohmann::json j;
  auto rows = [](const auto& M) {
    nlohmann::json out = nlohmann::json::array();
    for (Eigen::Index i = 0; i < M.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index k = 0; k < M.cols(); ++k) row.push_back(M(i, k));
      out.push_back(row);
    }
    return out;
  };
  j["mode"] = mode_name(r.mode);
  j["transform"] = rows(r.transform);
  const Eigen::Vector3d t = r.transform.topRightCorner<3, 1>();
  j["translation"] = {t.x(), t.y(), t.z()};
  if (r.mode == CpdMode::Rigid) {
    j["rotation"] = rows(r.similarity.R);
    j["scale"] = r.similarity.scale;
  }
  j["sigma2"] = r.sigma2;
  j["iterations"] = r.iterations;
  j["converged"] = r.converged;
  j["stop_reason"] = r.stop_reason;
  j["seconds"] = r.seconds;
  j["rms"] = r.rms;
  // Per resolution level, coarse to fine: what each stage did and why it
  // stopped (with several starts, the first level names the winner).
  j["levels"] = nlohmann::json::array();
  for (const CpdLevel& l : r.levels)
    j["levels"].push_back({{"stage", l.stage},
                           {"fixed_points", l.fixed_points},
                           {"moving_points", l.moving_points},
                           {"iterations", l.iterations},
                           {"sigma2", l.sigma2},
                           {"seconds", l.seconds},
                           {"stop_reason", l.stop_reason}});
  return j;
}

void add_register_command(CLI::App& app, Context& context) {
  auto* cmd = app.add_subcommand("register", "Register a moving surface onto a fixed one (Coherent Point Drift)");
  struct Args {
    std::string moving, fixed, output, mode, correspondence;
    int starts = 0;  // 0: from the preset
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("moving", a->moving, "Surface to move (GMM centroids)")->required();
  cmd->add_option("fixed", a->fixed, "Surface to move onto (data)")->required();
  cmd->add_option("-o,--output", a->output, "Moved surface (any writable mesh format)")->required();
  cmd->add_option("--mode", a->mode, "rigid, affine or nonrigid (default: from the preset)")
      ->check(CLI::IsMember({"rigid", "affine", "nonrigid"}));
  cmd->add_option("--starts", a->starts,
                  "Rigid/affine: coarse-level starts, 1-7 (the given pose, then +-45 deg about x, y, z); for partial "
                  "surfaces (default: from the preset)")
      ->check(CLI::Range(1, 7));
  cmd->add_option("--correspondence", a->correspondence,
                  "CSV with, for each fixed vertex, the matched moving vertex and the distance (mm)");
  cmd->callback([&context, a] {
    CpdOptions options = context.settings().registration;
    if (a->mode == "rigid") options.mode = CpdMode::Rigid;
    if (a->mode == "affine") options.mode = CpdMode::Affine;
    if (a->mode == "nonrigid") options.mode = CpdMode::Nonrigid;
    if (a->starts > 0) options.starts = a->starts;
    const Mesh moving = read_mesh(a->moving, {.allow_point_cloud = true});
    const Mesh fixed = read_mesh(a->fixed, {.allow_point_cloud = true});
    context.info("registering " + std::to_string(moving.num_vertices()) + " onto " +
                 std::to_string(fixed.num_vertices()) + " points (" + mode_name(options.mode) + ")");
    RegistrationResult r;
    try {
      r = register_cpd(moving.V, fixed.V, options);
    } catch (const InputError& e) {
      // Name the file the bad point set came from.
      const bool is_moving = e.context().field.rfind("moving", 0) == 0;
      throw InputError(e.problem(), {is_moving ? a->moving : a->fixed, {}, e.context().field}, e.hint());
    }
    Mesh out = moving;
    out.V = r.moved;
    out.frame = fixed.frame;
    write_mesh(out, a->output);
    if (!a->correspondence.empty()) {
      std::string csv = "fixed_index,moving_index,distance_mm\n";
      for (Eigen::Index n = 0; n < r.correspondence.size(); ++n)
        csv += std::to_string(n) + "," + std::to_string(r.correspondence(n)) + "," +
               std::to_string(r.match_distance(n)) + "\n";
      write_text_atomically(a->correspondence, csv);
    }
    context.record_config(a->output);
    std::printf("%s -> %s: %s, %d iterations, %s (%s), rms %.4f mm, sigma2 %.4g mm^2, %.2f s\n", a->moving.c_str(),
                a->fixed.c_str(), mode_name(r.mode).c_str(), r.iterations, r.converged ? "converged" : "NOT converged",
                r.stop_reason.c_str(), r.rms, r.sigma2, r.seconds);
    context.write_summary(registration_json(r));
  });
}

}  // namespace cranio::app
