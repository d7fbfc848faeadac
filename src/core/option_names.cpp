#include "core/option_names.h"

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
  std::string python(name);
  std::replace(python.begin(), python.end(), '-', '_');
  return python;
}

}  // namespace granpack
