// `cranio demo`: the project's main job on generated and bundled data.
#include <memory>

#include "commands.h"

#ifndef CRANIO_SHARED_DATA_DIR
#define CRANIO_SHARED_DATA_DIR ""
#endif

namespace cranio::app {

void add_demo_command(CLI::App& app, Context& context) {
  auto* demo = app.add_subcommand("demo", "Run the main job on generated and bundled data");
  auto out_dir = std::make_shared<std::string>("cranio-demo");
  demo->add_option("-o,--out", *out_dir, "Output folder (created if missing)")->capture_default_str();
  demo->callback([&context, out_dir] {
    const DemoRun r = run_demo(*out_dir, CRANIO_SHARED_DATA_DIR, context.run());
    context.write_summary(r);
  });
}

}  // namespace cranio::app
