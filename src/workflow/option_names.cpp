#include "workflow/option_names.h"

#include <algorithm>
#include <atomic>

namespace granpack {

namespace {
std::atomic<OptionSpelling> spelling{OptionSpelling::CommandLine};
}  // namespace

void set_option_spelling(OptionSpelling s) { spelling.store(s); }
OptionSpelling option_spelling() { return spelling.load(); }

std::string option(std::string_view name) {
  if (option_spelling() == OptionSpelling::CommandLine) return "--" + std::string(name);
  if (name == "in") return "packing";  // the command's input file is the Python functions' first argument
  std::string python(name);
  std::replace(python.begin(), python.end(), '-', '_');
  return python;
}

std::string option_flag(std::string_view name) {
  return option_spelling() == OptionSpelling::CommandLine ? option(name) : option(name) + "=True";
}

}  // namespace granpack
