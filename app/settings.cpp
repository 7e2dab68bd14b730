#include "settings.h"

#include <set>

namespace cranio::app {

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
  std::set<std::string> known;
  settings.for_each_section([&](const std::string& name, auto& options) {
    known.insert(name);
    read_section(doc, name, options);
  });
  for (const auto& [name, values] : doc.sections)
    if (!known.count(name)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError("unknown section [" + name + "]", {doc.source}, "known sections: " + list);
    }
  return settings;
}

ConfigDocument to_document(Settings settings, const std::string& source) {
  ConfigDocument doc;
  doc.source = source;
  settings.for_each_section([&](const std::string& name, auto& options) { write_section(doc, name, options); });
  return doc;
}

}  // namespace cranio::app
