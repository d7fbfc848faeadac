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

// The verdict on a packing read from `file`, with the stress target it was
// held at from packing.h5's record.protocol ("p_target" of a prepared
// packing): the pressure, or sigma_zz where the cell was uniaxial ("cell":
// "uniaxial", the enthalpy path), or none: no record, a LAMMPS dump, or a
// protocol whose p_target is not held (the damped uniaxial compression
// stops within a factor of it; relax: fixed cell after reaching p_t, p ends
// only near it). InputError, naming `file`, for a record that is not JSON
// or a p_target that is not a number > 0.
EquilibriumVerdict recorded_verdict(const System& system, const PackingMeasures& m, const io::RunRecord& record,
                                    const std::string& file, const EquilibriumTolerances& tolerances);

// "<command>: at equilibrium" or "<command>: NOT at equilibrium: <reasons>".
std::string verdict_line(const std::string& command, const EquilibriumVerdict& verdict);

}  // namespace granpack::cli
