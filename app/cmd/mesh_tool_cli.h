// Shared by the mesh tool commands (cmd_mesh_tools.cpp, cmd_mesh_edit.cpp).
#pragma once

#include "commands.h"

namespace cranio::app {

// A `mesh <name> <input> <output> [--ascii]` subcommand filling `rq`.
CLI::App* add_mesh_tool(CLI::App& mesh, Context& context, const char* name, const char* help, MeshToolRequest& rq);
// One line of counts before and after, the report's scalars, the --json summary.
void print_mesh_tool_run(const MeshToolRun& r, Context& context);
// decimate, smooth, crop, transform.
void add_mesh_edit_commands(CLI::App& mesh, Context& context);

}  // namespace cranio::app
