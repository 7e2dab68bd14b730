// Registration of the subcommands; each lives in its own cmd_*.cpp.
#pragma once

#include <CLI/CLI.hpp>

#include <cranio/registration.h>

#include "cli_support.h"

namespace cranio::app {

void add_mesh_commands(CLI::App& app, Context& context);
void add_demo_command(CLI::App& app, Context& context);
void add_register_command(CLI::App& app, Context& context);
void add_features_command(CLI::App& app, Context& context);
void add_compare_command(CLI::App& app, Context& context);
void add_surface_command(CLI::App& app, Context& context);
void add_phantom_command(CLI::App& app, Context& context);
void add_atlas_commands(CLI::App& app, Context& context);

// JSON and text renderings of a MeshInfo, shared by `mesh info` and `demo`.
nlohmann::json mesh_info_json(const MeshInfo& info);
std::string mesh_info_text(const MeshInfo& info);
nlohmann::json registration_json(const RegistrationResult& result);

}  // namespace cranio::app
