// What every command that judges a packing needs to give the one verdict
// on mechanical equilibrium (measure/equilibrium.h, docs/preparation.md
// "Equilibrium"): the tolerances as command-line options, parsed and checked
// the same way everywhere, the target pressure the packing records, and the
// line that prints the verdict.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "io/state_file.h"
#include "measure/equilibrium.h"

namespace granpack::cli {

// --pressure-tolerance, --force-tolerance, --torque-tolerance and
// --backbone-floor; defaults: EquilibriumTolerances'. Bad values are refused
// while parsing (exit 2, naming the option).
struct EquilibriumOptions {
  EquilibriumTolerances tolerances;

  void add_to(CLI::App& cmd);
  nlohmann::json to_json() const;            // for checkpoints
  void from_json(const nlohmann::json& j);   // validated (InputError)
};

// The target pressure p_t a packing was held at, from packing.h5's
// record.protocol ("p_target" of a prepared packing), or none: no record, a
// LAMMPS dump, or a protocol whose p_target is no pressure the packing is
// held at (uniaxial: a target axial stress; relax: fixed cell after reaching
// p_t, p ends only near it). `file` names the packing in the InputError for
// a record that is not JSON or a p_target that is not a number > 0.
std::optional<double> recorded_target_pressure(const io::RunRecord& record, const std::string& file);

// "<command>: at equilibrium" or "<command>: NOT at equilibrium: <reasons>".
std::string verdict_line(const std::string& command, const EquilibriumVerdict& verdict);

}  // namespace granpack::cli
