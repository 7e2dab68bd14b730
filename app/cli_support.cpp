#include "cli_support.h"

#include <cranio/core.h>

#include <cstdio>
#include <variant>

namespace cranio::app {

nlohmann::json config_json(const ConfigDocument& doc) {
  nlohmann::json j;
  for (const auto& [section, values] : doc.sections)
    for (const auto& [key, value] : values) std::visit([&](const auto& v) { j[section][key] = v; }, value);
  return j;
}

const Settings& Context::settings() {
  if (!settings_) {
    std::optional<std::filesystem::path> file;
    if (!options_.config_file.empty()) file = options_.config_file;
    settings_ = resolve_settings(options_.preset, file);
  }
  return *settings_;
}

void Context::record_config(const std::filesystem::path& output) {
  const auto target = std::filesystem::is_directory(output) ? output / "config.toml"
                                                            : std::filesystem::path(output.string() + ".config.toml");
  std::string source = "preset " + options_.preset;
  if (!options_.config_file.empty()) source += " + " + options_.config_file;
  const std::string text = "# Resolved cranio configuration (" + source + ")\n# cranio " + version() + "\n\n" +
                           to_toml(to_document(settings(), source));
  write_text_atomically(target, text);
}

void Context::write_summary(const nlohmann::json& summary) const {
  if (options_.json_file.empty()) return;
  write_text_atomically(options_.json_file, summary.dump(2) + "\n");
}

void Context::info(const std::string& message) const {
  if (options_.verbosity > 0) std::fprintf(stderr, "cranio: %s\n", message.c_str());
}

}  // namespace cranio::app
