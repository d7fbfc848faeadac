// How error messages name the option a user gave: `--max-steps 0` on the
// command line, `max_steps = 0` in Python (docs/python.md "Errors"). The
// library's checks are shared by both, so they spell options through these;
// the Python module switches the spelling once, at import.
#pragma once

#include <fmt/format.h>

#include <string>
#include <string_view>

namespace granpack {

enum class OptionSpelling { CommandLine, Python };

void set_option_spelling(OptionSpelling spelling);
OptionSpelling option_spelling();

// The option from its command-line name without the dashes: option("max-steps")
// is "--max-steps" or "max_steps".
std::string option(std::string_view name);

// A flag set: "--force" or "force=True".
std::string option_flag(std::string_view name);

// The option with the value given: "--max-steps 0" or "max_steps = 0".
template <class Value>
std::string option_value(std::string_view name, const Value& value) {
  return fmt::format(fmt::runtime(option_spelling() == OptionSpelling::CommandLine ? "{} {}" : "{} = {}"), option(name), value);
}

}  // namespace granpack
