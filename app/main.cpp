// cranio: the command-line program. This file is the one error boundary:
// typed errors become an exit code and one line on stderr. Process-wide
// state (OpenMP threads, VTK and DCMTK logging) is set here, once, from
// the [runtime] section (docs/architecture.md).
//   0 ok, 2 usage, 3 bad input, 4 computation failed, 5 finished with some
//   inputs failed, 6 the environment failed (docs/conventions.md)
#include <cranio/core.h>
#include <cranio/pipeline.h>

#include <cstdio>
#include <cstdlib>

#include "cmd/commands.h"

namespace {

int report(const char* kind, const std::string& message, int code) {
  std::fprintf(stderr, "cranio: %s%s\n", kind, message.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace cranio;
  // Fault injection for the store's crash test (tests/test_store_durability.cpp):
  // the process ends right after its N-th durable step (core/durable.h).
  if (const char* at = std::getenv("CRANIO_TEST_CRASH_AT")) set_crash_point(std::atoi(at));
  CLI::App app{"cranio: head surfaces from CT, normative atlases, and shape comparison for craniofacial teams"};
  app.set_version_flag("--version", std::string("cranio ") + version());
  app.require_subcommand(1);
  app.fallthrough();  // global flags may follow the subcommand

  app::GlobalOptions global;
  app.add_option("--config", global.config_file, "TOML file whose values override the preset")
      ->check(CLI::ExistingFile);
  app.add_option("--preset", global.preset, "Named preset: default or thesis")->capture_default_str();
  app.add_option("--json", global.json_file, "Write a machine-readable summary of the command to this file");
  app.add_flag("-v,--verbose", global.verbosity, "Progress and diagnostics on stderr (repeat for more)");

  app::Context context(global);
  app::add_mesh_commands(app, context);
  app::add_features_command(app, context);
  app::add_compare_command(app, context);
  app::add_follow_up_command(app, context);
  app::add_register_command(app, context);
  app::add_surface_command(app, context);
  app::add_phantom_command(app, context);
  app::add_atlas_commands(app, context);
  app::add_ingest_command(app, context);
  app::add_pacs_commands(app, context);
  app::add_demo_command(app, context);
  // Once the flags are parsed and before any command runs: resolve the
  // settings and apply [runtime] (threads, library logging) to the process.
  // The --json file's name and folder are checked then too: before the work.
  app.parse_complete_callback([&context, &global] {
    if (!global.json_file.empty()) require_output_file(global.json_file, "--json", {".json"});
    (void)context.settings();
  });

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version
  } catch (const CLI::ParseError& e) {
    // CLI11's own message names the flag; exit 2 for every usage error.
    app.exit(e);
    return 2;
  } catch (const InputError& e) {
    return report("", e.what(), 3);
  } catch (const EnvironmentError& e) {
    return report("environment: ", e.what(), 6);
  } catch (const std::filesystem::filesystem_error& e) {
    // A file operation no cranio check caught first: the machine (exit 6) or the path (exit 3).
    const std::string what = e.path1().string() + ": " + e.code().message();
    return environment_errno(e.code().value()) ? report("environment: ", what, 6) : report("", what, 3);
  } catch (const ComputationError& e) {
    return report("computation failed: ", e.what(), 4);
  } catch (const std::bad_alloc&) {
    return report("computation failed: ", "out of memory; try a smaller input or decimate it first", 4);
  } catch (const std::exception& e) {
    return report("internal error: ", std::string(e.what()) + " (please report this)", 4);
  }
  return context.exit_code();
}
