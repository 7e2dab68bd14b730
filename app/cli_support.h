// What every subcommand shares: global flags, the settings tree with the
// command's flags applied, the --json summary and progress on stderr.
#pragma once

#include <cranio/pipeline.h>
#include <CLI/CLI.hpp>

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cranio::app {

struct GlobalOptions {
  std::string preset = "default";
  std::string config_file;  // empty: none
  std::string json_file;    // empty: no JSON summary
  int verbosity = 0;        // -v: 1, -vv: 2
};

class Context {
 public:
  // `options` is filled by the argument parser after construction; it must
  // outlive the context.
  explicit Context(const GlobalOptions& options) : options_(options) {}

  // Resolved once, by main right after parsing; [runtime] is applied to the
  // process then (the only place cranio changes process-wide state).
  // Commands apply their flags to it before they run, so that the record
  // is what ran.
  Settings& settings();
  // Marks a flag that changed a setting, for the record's source line.
  void flagged(const std::string& flag) { flags_.push_back(flag); }
  // Binds `flag` to a setting: when the flag is given, `apply` sets it as
  // the settings are resolved, and the flag is recorded, in one step.
  void bind(const std::string& flag, std::function<void(Settings&)> apply) {
    bound_.push_back({flag, std::move(apply)});
  }
  // The run: settings as they are now, their source, and sinks: results to
  // stdout; progress to stderr with -v (or, if asked, whenever stderr is a
  // terminal).
  Run run(bool progress_at_terminal = false);

  void write_summary(const nlohmann::json& summary) const;  // if --json was given
  void info(const std::string& message) const;              // stderr with -v
  [[nodiscard]] const GlobalOptions& options() const { return options_; }
  // A command that finished but with some inputs failed (ingest) sets a
  // non-zero exit status here; main returns it (docs/conventions.md).
  void set_exit_code(int code) { exit_code_ = code; }
  [[nodiscard]] int exit_code() const { return exit_code_; }

 private:
  const GlobalOptions& options_;
  std::optional<Settings> settings_;
  std::vector<std::string> flags_;
  std::vector<std::pair<std::string, std::function<void(Settings&)>>> bound_;
  int exit_code_ = 0;
};

// --units mm|cm|m|auto, bound to [input] units: for every command that
// reads a surface.
void add_units_option(CLI::App* command, Context& context);

}  // namespace cranio::app
