// What every command that judges a packing needs to give the one verdict
// on mechanical equilibrium (measure/equilibrium.h, docs/preparation.md
// "Equilibrium"): the tolerances as command-line options, parsed and checked
// the same way everywhere, the target pressure the packing records, and the
// line that prints the verdict (the verdict itself: measure/recorded_verdict.h).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "workflow/packing_gates.h"

namespace granpack::cli {

// --pressure-tolerance, --force-tolerance, --torque-tolerance and
// --backbone-floor; defaults: EquilibriumTolerances'. Bad values are refused
// while parsing (exit 2, naming the option).
struct EquilibriumOptions {
  EquilibriumTolerances tolerances;

  void add_to(CLI::App& cmd);
};

// As a checkpoint stores them, by their option names; read back validated (InputError).
void to_json(nlohmann::json& j, const EquilibriumOptions& o);
void from_json(const nlohmann::json& j, EquilibriumOptions& o);

// "<command>: at equilibrium" or "<command>: NOT at equilibrium: <reasons>".
std::string verdict_line(const std::string& command, const EquilibriumVerdict& verdict);

}  // namespace granpack::cli
