// The granpack subcommands (docs/cli.md "Common to every command"). Each add_*_command
// registers one subcommand on the application and sets its callback; the
// callback throws InputError (exit 2) or PhysicsError (exit 1) and main()
// maps them onto exit codes. Each lives in its own cmd_*.cpp.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace granpack::cli {

// `granpack --threads T`'s T, where it was given (bench then times T alone).
std::optional<std::string>& global_threads();

void add_prepare_command(CLI::App& app);
void add_forces_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_theory_command(CLI::App& app);
void add_moduli_command(CLI::App& app);
void add_sound_command(CLI::App& app);
void add_modes_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_reproduce_command(CLI::App& app);
void add_analyze_command(CLI::App& app);

}  // namespace granpack::cli
