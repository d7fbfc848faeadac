// What the command line says when it cannot parse (exit 2): a value that is
// not a number names the option and says that values are SI numbers
// without units; an unknown command names the closest one; list options
// refuse empty items; counts accept whole numbers written like 1e4.
// (CLI11 puts the option's name before a check's message.)
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace granpack::cli {

// The message for a CLI11 parse error of `app` (its failure_message).
std::string parse_error_message(const CLI::App* app, const CLI::Error& e);

// argv[1] when it is neither an option nor one of app's commands, as the
// message that says so (with the closest command); none otherwise.
std::optional<std::string> unknown_command(const CLI::App& app, int argc, char** argv);

// A comma-separated list of numbers into `target` ("0,0.5,1"; an empty item,
// which CLI11's own splitting would drop, is refused).
CLI::Option* add_number_list(CLI::App& cmd, const std::string& name, std::vector<double>& target, const std::string& help);

// A transform for a count: "1e4" -> "10000"; a number that is not whole is refused.
CLI::Validator whole_number();

}  // namespace granpack::cli
