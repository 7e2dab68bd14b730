// Human-editable configuration (TOML). Each stage's Options struct maps 1:1
// onto one section through a `visit` member:
//
//   struct SmoothOptions {
//     int iterations = 20;  // passes
//     template <class V> void visit(V& v) { v("iterations", iterations); }
//   };
//
// ConfigReader fills an Options struct from a section and rejects unknown
// keys and wrong types; ConfigWriter records the resolved values so that
// every result can be written next to the configuration that produced it.
#pragma once

#include <cranio/core/error.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace cranio {

using ConfigValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

// section name (dotted, e.g. "surface.smooth") -> key -> value
struct ConfigDocument {
  std::string source;  // file path or "preset NAME", for messages
  std::map<std::string, std::map<std::string, ConfigValue>> sections;
};

// Parses TOML text. Tables nest into dotted section names. Throws ConfigError.
ConfigDocument parse_config(const std::string& text, const std::string& source);
ConfigDocument read_config(const std::filesystem::path& path);
// Serialises to TOML; sections and keys in sorted order.
std::string to_toml(const ConfigDocument& doc);
// Values of `overlay` replace those of `base`, key by key.
void merge_into(ConfigDocument& base, const ConfigDocument& overlay);

class ConfigReader {
 public:
  ConfigReader(const ConfigDocument& doc, std::string section);

  void operator()(const char* key, double& value);
  void operator()(const char* key, int& value);
  void operator()(const char* key, bool& value);
  void operator()(const char* key, std::string& value);
  void operator()(const char* key, std::vector<double>& value);
  template <class E>
  void choice(const char* key, E& value, std::initializer_list<std::pair<const char*, E>> names) {
    std::string text;
    if (!read_string(key, text)) return;
    for (const auto& [name, e] : names)
      if (text == name) {
        value = e;
        return;
      }
    std::string allowed;
    for (const auto& [name, e] : names) allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    bad_value(key, "'" + text + "' is not one of: " + allowed);
  }
  // Throws ConfigError if the section holds keys nobody asked for.
  void finish() const;

 private:
  bool read_string(const char* key, std::string& value);
  const ConfigValue* find(const char* key);
  [[noreturn]] void bad_value(const char* key, const std::string& problem) const;

  const ConfigDocument& doc_;
  std::string section_;
  const std::map<std::string, ConfigValue>* values_ = nullptr;
  std::set<std::string> used_;
};

class ConfigWriter {
 public:
  ConfigWriter(ConfigDocument& doc, std::string section);
  void operator()(const char* key, const double& value);
  void operator()(const char* key, const int& value);
  void operator()(const char* key, const bool& value);
  void operator()(const char* key, const std::string& value);
  void operator()(const char* key, const std::vector<double>& value);
  template <class E>
  void choice(const char* key, const E& value, std::initializer_list<std::pair<const char*, E>> names) {
    for (const auto& [name, e] : names)
      if (value == e) (*this)(key, std::string(name));
  }

 private:
  std::map<std::string, ConfigValue>& values_;
};

// Reads one Options struct from its section (missing keys keep defaults).
template <class Options>
void read_section(const ConfigDocument& doc, const std::string& section, Options& options) {
  ConfigReader reader(doc, section);
  options.visit(reader);
  reader.finish();
}

template <class Options>
void write_section(ConfigDocument& doc, const std::string& section, Options options) {
  ConfigWriter writer(doc, section);
  options.visit(writer);
}

}  // namespace cranio
