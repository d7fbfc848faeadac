#include "io/config.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace granpack::io {

ConfigReader ConfigReader::from_string(const std::string& text, const std::string& source_name) {
  ConfigReader r;
  r.text_ = text;
  r.name_ = source_name;
  try {
    r.table_ = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: {}", source_name, e.source().begin.line, e.source().begin.column, e.description()));
  }
  return r;
}

ConfigReader ConfigReader::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open configuration file", path));
  std::stringstream text;
  text << in.rdbuf();
  return from_string(text.str(), path);
}

toml::node_view<const toml::node> ConfigReader::lookup(const std::string& key) {
  read_.insert(key);
  return std::as_const(table_).at_path(key);
}

bool ConfigReader::has(const std::string& key) const { return static_cast<bool>(table_.at_path(key)); }

std::string ConfigReader::place(const std::string& key) const {
  const auto node = table_.at_path(key);
  if (!node) return name_;
  const toml::source_region& where = node.node()->source();
  return fmt::format("{}:{}:{}", name_, where.begin.line, where.begin.column);
}

void ConfigReader::wrong_type(const std::string& key, const char* expected) const {
  std::ostringstream got;
  got << table_.at_path(key).type();  // "string", "integer", "floating-point", ...
  throw InputError(fmt::format("{}: key '{}' must be {}, not a {}", place(key), key, expected, got.str()));
}

double ConfigReader::number(const std::string& key, double fallback) {
  const auto node = lookup(key);
  if (!node) return fallback;
  if (auto v = node.value_exact<double>()) {
    if (!std::isfinite(*v)) throw InputError(fmt::format("{}: key '{}' = {}: must be a finite number", place(key), key, *v));
    return *v;
  }
  if (auto v = node.value_exact<std::int64_t>()) return static_cast<double>(*v);
  wrong_type(key, "a number");
}

std::int64_t ConfigReader::integer(const std::string& key, std::int64_t fallback) {
  const auto node = lookup(key);
  if (!node) return fallback;
  if (auto v = node.value_exact<std::int64_t>()) return *v;
  wrong_type(key, "an integer");
}

bool ConfigReader::boolean(const std::string& key, bool fallback) {
  const auto node = lookup(key);
  if (!node) return fallback;
  if (auto v = node.value_exact<bool>()) return *v;
  wrong_type(key, "true or false");
}

std::string ConfigReader::text(const std::string& key, const std::string& fallback) {
  const auto node = lookup(key);
  if (!node) return fallback;
  if (auto v = node.value_exact<std::string>()) return *v;
  wrong_type(key, "a string");
}

void ConfigReader::finish() const {
  std::vector<std::string> unknown;
  // Walk every leaf of the table, building its dotted key.
  auto walk = [&](auto&& self, const toml::table& t, const std::string& prefix) -> void {
    for (const auto& [k, node] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const toml::table* sub = node.as_table(); sub && !read_.count(key))
        self(self, *sub, key);
      else if (!read_.count(key))
        unknown.push_back(key);
    }
  };
  walk(walk, table_, "");
  if (unknown.empty()) return;
  std::string allowed;
  for (const auto& k : read_) allowed += (allowed.empty() ? "" : ", ") + k;
  throw InputError(fmt::format("{}: unknown key '{}' (allowed keys: {})", place(unknown.front()), unknown.front(), allowed));
}

}  // namespace granpack::io
