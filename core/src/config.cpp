// TOML presets and config files (toml++ stays private to this file).
#include <cranio/core/atomic_file.h>
#include <cranio/core/config.h>

#include <toml++/toml.h>
#include <charconv>
#include <fstream>
#include <sstream>

namespace cranio {
namespace {

[[noreturn]] void config_fail(const std::string& source, const std::string& field, const std::string& problem,
                              const std::string& hint = {}) {
  throw ConfigError(problem, {source, {}, field}, hint);
}

void flatten(const toml::table& table, const std::string& prefix, ConfigDocument& doc) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    if (const auto* sub = node.as_table()) {
      flatten(*sub, prefix.empty() ? name : prefix + "." + name, doc);
      continue;
    }
    if (prefix.empty())
      config_fail(doc.source, name, "key outside any [section]", "put it under the section of the stage it configures");
    auto& values = doc.sections[prefix];
    const std::string field = "[" + prefix + "] " + name;
    if (auto b = node.value_exact<bool>())
      values[name] = *b;
    else if (auto i = node.value_exact<std::int64_t>())
      values[name] = *i;
    else if (auto d = node.value_exact<double>())
      values[name] = *d;
    else if (auto s = node.value_exact<std::string>())
      values[name] = *s;
    else if (const auto* arr = node.as_array()) {
      std::vector<double> list;
      for (auto&& item : *arr) {
        auto v = item.value<double>();
        if (!v) config_fail(doc.source, field, "arrays must hold numbers only");
        list.push_back(*v);
      }
      values[name] = list;
    } else {
      config_fail(doc.source, field, "unsupported value type", "use a number, boolean, string or array of numbers");
    }
  }
}

std::string type_name(const ConfigValue& v) {
  switch (v.index()) {
    case 0:
      return "a boolean";
    case 1:
      return "an integer";
    case 2:
      return "a number";
    case 3:
      return "a string";
    default:
      return "an array";
  }
}

void append_toml_double(std::string& out, double v) {
  char buf[40];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, p);
  if (s == "inf")
    s = "inf";
  else if (s == "-inf")
    s = "-inf";
  else if (s.find_first_of(".en") == std::string::npos)
    s += ".0";
  out += s;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

ConfigDocument parse_config(const std::string& text, const std::string& source) {
  ConfigDocument doc;
  doc.source = source;
  try {
    const toml::table table = toml::parse(text, source);
    flatten(table, "", doc);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    config_fail(source, "line " + std::to_string(where.line), "TOML syntax error: " + std::string(e.description()),
                "fix the file's syntax");
  }
  return doc;
}

ConfigDocument read_config(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    config_fail(path.string(), {}, "config file not found", "check the --config path");
  return parse_config(read_file_bytes(path), path.string());
}

std::string to_toml(const ConfigDocument& doc) {
  std::string out;
  for (const auto& [section, values] : doc.sections) {
    if (!out.empty()) out += "\n";
    out += "[" + section + "]\n";
    for (const auto& [key, value] : values) {
      out += key + " = ";
      std::visit(
          [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, bool>)
              out += v ? "true" : "false";
            else if constexpr (std::is_same_v<T, std::int64_t>)
              out += std::to_string(v);
            else if constexpr (std::is_same_v<T, double>)
              append_toml_double(out, v);
            else if constexpr (std::is_same_v<T, std::string>)
              out += quoted(v);
            else {
              out += "[";
              for (std::size_t i = 0; i < v.size(); ++i) {
                if (i) out += ", ";
                append_toml_double(out, v[i]);
              }
              out += "]";
            }
          },
          value);
      out += "\n";
    }
  }
  return out;
}

void merge_into(ConfigDocument& base, const ConfigDocument& overlay) {
  for (const auto& [section, values] : overlay.sections)
    for (const auto& [key, value] : values) base.sections[section][key] = value;
  base.source = overlay.source;
}

ConfigReader::ConfigReader(const ConfigDocument& doc, std::string section) : doc_(doc), section_(std::move(section)) {
  const auto it = doc_.sections.find(section_);
  if (it != doc_.sections.end()) values_ = &it->second;
}

const ConfigValue* ConfigReader::find(const char* key) {
  if (!values_) return nullptr;
  const auto it = values_->find(key);
  if (it == values_->end()) return nullptr;
  used_.insert(key);
  return &it->second;
}

void ConfigReader::bad_value(const char* key, const std::string& problem) const {
  config_fail(doc_.source, "[" + section_ + "] " + key, problem);
}

void ConfigReader::operator()(const char* key, double& value) {
  const ConfigValue* v = find(key);
  if (!v) return;
  if (const auto* d = std::get_if<double>(v))
    value = *d;
  else if (const auto* i = std::get_if<std::int64_t>(v))
    value = static_cast<double>(*i);
  else
    bad_value(key, "expected a number, got " + type_name(*v));
}

void ConfigReader::operator()(const char* key, int& value) {
  const ConfigValue* v = find(key);
  if (!v) return;
  const auto* i = std::get_if<std::int64_t>(v);
  if (!i) bad_value(key, "expected an integer, got " + type_name(*v));
  if (*i < INT32_MIN || *i > INT32_MAX) bad_value(key, "integer out of range");
  value = static_cast<int>(*i);
}

void ConfigReader::operator()(const char* key, bool& value) {
  const ConfigValue* v = find(key);
  if (!v) return;
  const auto* b = std::get_if<bool>(v);
  if (!b) bad_value(key, "expected true or false, got " + type_name(*v));
  value = *b;
}

void ConfigReader::operator()(const char* key, std::string& value) {
  read_string(key, value);
}

bool ConfigReader::read_string(const char* key, std::string& value) {
  const ConfigValue* v = find(key);
  if (!v) return false;
  const auto* s = std::get_if<std::string>(v);
  if (!s) bad_value(key, "expected a string, got " + type_name(*v));
  value = *s;
  return true;
}

void ConfigReader::operator()(const char* key, std::vector<double>& value) {
  const ConfigValue* v = find(key);
  if (!v) return;
  const auto* a = std::get_if<std::vector<double>>(v);
  if (!a) bad_value(key, "expected an array of numbers, got " + type_name(*v));
  value = *a;
}

void ConfigReader::finish() const {
  if (!values_) return;
  for (const auto& [key, value] : *values_)
    if (!used_.count(key))
      config_fail(doc_.source, "[" + section_ + "] " + key, "unknown key",
                  "check its spelling against configs/default.toml");
}

ConfigWriter::ConfigWriter(ConfigDocument& doc, std::string section) : values_(doc.sections[section]) {}
void ConfigWriter::operator()(const char* key, const double& value) {
  values_[key] = value;
}
void ConfigWriter::operator()(const char* key, const int& value) {
  values_[key] = static_cast<std::int64_t>(value);
}
void ConfigWriter::operator()(const char* key, const bool& value) {
  values_[key] = value;
}
void ConfigWriter::operator()(const char* key, const std::string& value) {
  values_[key] = value;
}
void ConfigWriter::operator()(const char* key, const std::vector<double>& value) {
  values_[key] = value;
}

}  // namespace cranio
