// What every subcommand shares: global flags, settings, the JSON summary,
// the resolved-config record and progress messages on stderr.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "settings.h"

namespace cranio::app {

struct GlobalOptions {
  std::string preset = "default";
  std::string config_file;  // empty: none
  std::string json_file;    // empty: no JSON summary
  int verbosity = 0;        // -v: 1, -vv: 2
};

// A config document as JSON: {section: {key: value}}.
nlohmann::json config_json(const ConfigDocument& doc);

// One Options struct as a JSON object of its config keys.
template <class Options>
nlohmann::json options_json(Options options) {
  ConfigDocument doc;
  write_section(doc, "options", options);
  return config_json(doc)["options"];
}

class Context {
 public:
  // `options` is filled by the argument parser after construction; it must
  // outlive the context.
  explicit Context(const GlobalOptions& options) : options_(options) {}

  // Resolved once, on first use, so that --config errors surface only for
  // commands that need settings.
  const Settings& settings();
  // Writes the resolved configuration as `<output>.config.toml` (or
  // `config.toml` inside an output folder).
  void record_config(const std::filesystem::path& output);
  // Writes the --json summary if one was asked for.
  void write_summary(const nlohmann::json& summary) const;
  // Progress and diagnostics on stderr, shown with -v.
  void info(const std::string& message) const;

  [[nodiscard]] const GlobalOptions& options() const { return options_; }

 private:
  const GlobalOptions& options_;
  std::optional<Settings> settings_;
};

}  // namespace cranio::app
