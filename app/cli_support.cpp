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
      flags_.push_back(flag);
    }
    apply_runtime(settings_->runtime);
  }
  return *settings_;
}

void Context::bind(const std::string& flag, std::function<void(Settings&)> apply) {
  if (settings_) {
    apply(*settings_);
    flags_.push_back(flag);
  } else {
    bound_.push_back({flag, std::move(apply)});
  }
}

CLI::Option* add_setting_flag(CLI::App* command, Context& context, const std::string& name, const std::string& help,
                              std::function<void(Settings&)> set) {
  return command->add_flag_callback(
      name, [&context, name, set] { context.bind(name, set); }, help);
}

void add_units_option(CLI::App* command, Context& context) {
  add_setting<std::string>(command, context, "--units",
                           "Units of the surface files: mm, cm, m, or auto (recognised from a head's size; default)",
                           [](Settings& s, const std::string& units) { s.input.units = units; })
      ->check(CLI::IsMember({"mm", "cm", "m", "auto"}));
}

CLI::Option* add_frame_options(CLI::App* command, FrameRequest& frame, const std::string& name) {
  CLI::Option* o = command->add_option(
      name, frame.frame,
      "Frame of the inputs: an orientation code (lps = DICOM patient, ras, lsa, ...: where +x, +y, +z point), "
      "landmarks:FILE (.mrk.json, .fcsv, .csv name,x,y,z, .vtp), or auto (3dMD scans: aligned to a reference head); "
      "outputs are in LPS, and a CT stays in its headers' LPS");
  if (!frame.frame.empty()) o->capture_default_str();
  command->add_option("--reference", frame.reference,
                      "Reference head in LPS for " + name +
                          " auto (default: generated heads with and without a face, and the bundled template vault)");
  command->add_flag("--accept-low-confidence", frame.accept_low_confidence,
                    "Go on when the automatic frame's confidence is low (otherwise exit 3)");
  return o;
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
