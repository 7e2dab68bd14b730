// The settings tree: defaults <- preset <- config file, and its record.
#include <cranio/core.h>
#include <cranio/io.h>
#include <cranio/pipeline.h>

#include <malloc.h>
#include <omp.h>

#include <limits>

#include <set>
#include <variant>

namespace cranio {

Settings resolve_settings(const std::string& preset, const std::optional<std::filesystem::path>& config_file) {
  const auto& presets = builtin_presets();
  const auto it = presets.find(preset);
  if (it == presets.end()) {
    std::string names;
    for (const auto& [name, text] : presets) names += (names.empty() ? "" : ", ") + name;
    throw ConfigError("unknown preset '" + preset + "'", {{}, {}, "--preset"}, "choose one of: " + names);
  }
  ConfigDocument doc = parse_config(it->second, "preset " + preset);
  if (config_file) merge_into(doc, read_config(*config_file));

  Settings settings;
  const std::set<std::string> known = read_tree(doc, "", settings);
  for (const auto& [name, values] : doc.sections)
    if (!known.count(name)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError("unknown section [" + name + "]", {doc.source}, "known sections: " + list);
    }
  return settings;
}

ConfigDocument to_document(const Settings& settings, const std::string& source) {
  ConfigDocument doc;
  doc.source = source;
  write_tree(doc, "", settings);
  return doc;
}

nlohmann::json config_json(const ConfigDocument& doc) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [section, values] : doc.sections)
    for (const auto& [key, value] : values) {
      nlohmann::json& slot = j[section][key];  // a named reference: clang 14 captures no structured binding
      std::visit([&slot](const auto& v) { slot = v; }, value);
    }
  return j;
}

void apply_runtime(const RuntimeOptions& runtime) {
  if (runtime.threads < 0)
    throw ConfigError("threads must be 0 (all cores) or positive", {{}, {}, "[runtime] threads"});
  if (runtime.threads > 0) omp_set_num_threads(runtime.threads);
  set_vtk_warnings(!runtime.quiet_libraries);
  set_dcmtk_logging(!runtime.quiet_libraries);
  if (runtime.keep_freed_memory) {
    // No block gets its own mapping (those are unmapped on free and fault
    // anew on the next allocation) and the heap's top is never returned.
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
  }
}

void Run::info(const std::string& line) const {
  if (progress) progress(line);
}

void Run::say(const std::string& line) const {
  if (output) output(line);
}

void Run::notify(const std::string& line) const {
  if (notice) notice(line);
}

void record_config(const Run& run, const std::filesystem::path& output) {
  std::error_code ec;
  const auto target = std::filesystem::is_directory(output, ec)
                          ? output / "config.toml"
                          : std::filesystem::path(output.string() + ".config.toml");
  const std::string text = "# Resolved cranio configuration (" + run.source + ")\n# cranio " + version() + "\n\n" +
                           to_toml(to_document(run.settings, run.source));
  write_text_atomically(target, text);
}

}  // namespace cranio
