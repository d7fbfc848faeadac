// TOML input files (libtomlplusplus). A ConfigReader hands out values by
// dotted key ("material.shear_modulus") with a default, checks each value's
// type, and remembers which keys were read; finish() then refuses any key
// that nobody asked for, so a misspelt key is an error, not a silent
// default. Every message names the file, the key, the value and what is
// allowed (exit 2).
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <set>
#include <string>

namespace granpack::io {

class ConfigReader {
 public:
  ConfigReader() = default;  // an empty configuration (all defaults)
  static ConfigReader from_file(const std::string& path);
  static ConfigReader from_string(const std::string& text, const std::string& source_name);

  double number(const std::string& key, double fallback);
  std::int64_t integer(const std::string& key, std::int64_t fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  bool has(const std::string& key) const;

  // Throws InputError listing every key in the file that was never read.
  void finish() const;
  // The file's text, stored in packing.h5 with the run.
  const std::string& source_text() const { return text_; }
  const std::string& source_name() const { return name_; }

 private:
  toml::node_view<const toml::node> lookup(const std::string& key);
  [[noreturn]] void wrong_type(const std::string& key, const char* expected) const;
  // "file:line:column" of the key's value, or the file when it is absent.
  std::string place(const std::string& key) const;

  toml::table table_;
  std::string text_;
  std::string name_ = "(defaults)";
  std::set<std::string> read_;
};

}  // namespace granpack::io
