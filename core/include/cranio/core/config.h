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

// ---------------------------------------------------------------------------
// Settings trees. An Options struct that runs other stages holds their
// Options as members and lists them in a `subsections` member:
//
//   template <class S> void subsections(S& s) {
//     s.section("smoothing", smoothing);        // [atlas.smoothing]
//     s.shared("registration", registration);   // [atlas.registration], starting from [registration]
//   }
//
// A `shared` subsection first takes the values of the top-level section of
// the same name, then its own keys on top, so that one [registration] tunes
// every stage that registers and a stage can still differ key by key.
// The subsections of a shared node share too: [compare.registration.anneal]
// starts from [registration.anneal]. walk_tree calls f(section_name,
// options, base_section) for every node, parents first; base_section is the
// section a shared node (or its subsection) starts from, or empty.

template <class Options>
concept HasKeys = requires(Options& o, ConfigWriter& w) {
  o.visit(w);
};

template <class F>
struct TreeWalker {
  const std::string& prefix;
  const std::string& base;  // the section `prefix` starts from (shared), or empty
  F& f;
  template <class Child>
  void section(const char* name, Child& child);
  template <class Child>
  void shared(const char* name, Child& child);
};

template <class Options, class F>
void walk_tree(const std::string& name, Options& options, F& f, const std::string& base = {}) {
  if constexpr (HasKeys<Options>) f(name, options, base);
  if constexpr (requires(TreeWalker<F> & w) { options.subsections(w); }) {
    TreeWalker<F> walker{name, base, f};
    options.subsections(walker);
  }
}

template <class F>
template <class Child>
void TreeWalker<F>::section(const char* name, Child& child) {
  walk_tree(prefix.empty() ? std::string(name) : prefix + "." + name, child, f,
            base.empty() ? std::string() : base + "." + name);
}
template <class F>
template <class Child>
void TreeWalker<F>::shared(const char* name, Child& child) {
  walk_tree(prefix.empty() ? std::string(name) : prefix + "." + name, child, f, prefix.empty() ? "" : name);
}

// Fills a tree from `doc` (shared subsections from their base first) and
// returns the section names it knows. Unknown keys throw ConfigError.
template <class Options>
std::set<std::string> read_tree(const ConfigDocument& doc, const std::string& name, Options& options) {
  std::set<std::string> known;
  auto f = [&](const std::string& section, auto& o, const std::string& base) {
    known.insert(section);
    if (!base.empty()) read_section(doc, base, o);
    read_section(doc, section, o);
  };
  walk_tree(name, options, f);
  return known;
}

// Writes every section of a tree, every key, as resolved.
template <class Options>
void write_tree(ConfigDocument& doc, const std::string& name, Options options) {
  auto f = [&](const std::string& section, auto& o, const std::string&) { write_section(doc, section, o); };
  walk_tree(name, options, f);
}

}  // namespace cranio
