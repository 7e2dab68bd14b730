#include "cli_support.h"

#include <unistd.h>

#include <cranio/core.h>

#include <cstdio>
#include <filesystem>

namespace cranio::app {

Settings& Context::settings() {
  if (!settings_) {
    std::optional<std::filesystem::path> file;
    if (!options_.config_file.empty()) file = options_.config_file;
    settings_ = resolve_settings(options_.preset, file);
    for (const auto& [flag, apply] : bound_) {
      apply(*settings_);
      flagged(flag);
    }
    apply_runtime(settings_->runtime);
  }
  return *settings_;
}

void add_units_option(CLI::App* command, Context& context) {
  command
      ->add_option_function<std::string>(
          "--units",
          [&context](const std::string& units) {
            context.bind("--units", [units](Settings& s) { s.input.units = units; });
          },
          "Units of the surface files: mm, cm, m, or auto (recognised from a head's size; default)")
      ->check(CLI::IsMember({"mm", "cm", "m", "auto"}));
}

Run Context::run(bool progress_at_terminal) {
  Run r;
  r.settings = settings();
  r.source = "preset " + options_.preset;
  // The config's file name only: its folder is nobody's business in a report.
  if (!options_.config_file.empty())
    r.source += " + " + std::filesystem::path(options_.config_file).filename().string();
  if (!flags_.empty()) {
    r.source += " + flags";
    for (const std::string& f : flags_) r.source += " " + f;
  }
  const bool show = options_.verbosity > 0 || (progress_at_terminal && isatty(STDERR_FILENO) == 1);
  if (show) r.progress = [](const std::string& line) { std::fprintf(stderr, "cranio: %s\n", line.c_str()); };
  r.output = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
  r.notice = [](const std::string& line) { std::fprintf(stderr, "cranio: %s\n", line.c_str()); };
  return r;
}

void Context::write_summary(const nlohmann::json& summary) const {
  if (options_.json_file.empty()) return;
  write_text_atomically(options_.json_file, summary.dump(2) + "\n");
}

void Context::info(const std::string& message) const {
  if (options_.verbosity > 0) std::fprintf(stderr, "cranio: %s\n", message.c_str());
}

}  // namespace cranio::app
