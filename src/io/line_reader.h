// Line-by-line reading of a text input file (LAMMPS dumps and data files)
// with errors that name the file, the line and what was expected
// (InputError; docs/robustness-input.md).
#pragma once

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace granpack::io {

// The whitespace-separated words of a line.
inline std::vector<std::string> split_words(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  for (std::string w; s >> w;) out.push_back(w);
  return out;
}

class LineReader {
 public:
  LineReader(const std::filesystem::path& path, const std::string& kind) : path_(path.string()), kind_(kind), in_(path) {
    if (!in_) throw InputError(fmt::format("{}: cannot open {} (missing or unreadable)", path_, kind_));
    std::error_code ec;
    size_ = std::filesystem::file_size(path, ec);
    if (ec) size_ = 0;
  }
  std::uintmax_t file_size() const { return size_; }
  std::string next(const std::string& expecting) {
    std::string line;
    if (!std::getline(in_, line))
      throw InputError(fmt::format("{}: ends at line {} while expecting {} (truncated {}?)", path_, number_, expecting, kind_));
    ++number_;
    return line;
  }
  // The next line, or none at the end of the file.
  std::optional<std::string> maybe_next() {
    std::string line;
    if (!std::getline(in_, line)) return std::nullopt;
    ++number_;
    return line;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}:{}: {}", path_, number_, what));
  }
  // The next line as exactly `count` whitespace-separated words.
  std::vector<std::string> words(const std::string& expecting, std::size_t count) {
    const std::string line = next(expecting);
    const std::vector<std::string> out = split_words(line);
    if (out.size() != count) fail(fmt::format("expected {} ({} numbers), got '{}'", expecting, count, line));
    return out;
  }
  // A whole word as a number; `what` names the value for the message.
  double real(const std::string& word, const std::string& what) const {
    char* end = nullptr;
    const double v = std::strtod(word.c_str(), &end);
    if (word.empty() || *end != '\0') fail(fmt::format("{}: '{}' is not a number", what, word));
    if (!std::isfinite(v)) fail(fmt::format("{}: '{}' is not a finite number", what, word));
    return v;
  }
  long long integer(const std::string& word, const std::string& what) const {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(word.c_str(), &end, 10);
    if (word.empty() || *end != '\0' || errno == ERANGE) fail(fmt::format("{}: '{}' is not an integer", what, word));
    return v;
  }

 private:
  std::string path_, kind_;
  std::ifstream in_;
  std::size_t number_ = 0;
  std::uintmax_t size_ = 0;
};

}  // namespace granpack::io
