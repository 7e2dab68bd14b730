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
  // Binds `flag` to a setting: when the flag is given, `apply` sets it as
  // the settings are resolved (at once if they are already), and the flag
  // is recorded for the record's source line, in one step. Commands use
  // add_setting and add_setting_flag below rather than calling it.
  void bind(const std::string& flag, std::function<void(Settings&)> apply);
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

// An option that sets a setting: `name` as CLI11 takes it ("--mode"), and
// `set` applies the given value to the tree. The flag is recorded whenever
// it is given; nothing else may change the settings for a flag.
template <class T>
CLI::Option* add_setting(CLI::App* command, Context& context, const std::string& name, const std::string& help,
                         std::function<void(Settings&, const T&)> set) {
  return command->add_option_function<T>(
      name, [&context, name, set](const T& value) { context.bind(name, [set, value](Settings& s) { set(s, value); }); },
      help);
}
// A flag without a value that sets a setting.
CLI::Option* add_setting_flag(CLI::App* command, Context& context, const std::string& name, const std::string& help,
                              std::function<void(Settings&)> set);

// --units mm|cm|m|auto, bound to [input] units: for every command that
// reads a surface.
void add_units_option(CLI::App* command, Context& context);

// The input-frame flags of every command that places a surface in LPS:
// `name` (--input-frame; `mesh transform` calls it --frame), --reference
// and --accept-low-confidence. Returns the frame option.
CLI::Option* add_frame_options(CLI::App* command, FrameRequest& frame, const std::string& name = "--input-frame");

}  // namespace cranio::app
