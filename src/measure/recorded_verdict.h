// The one verdict on mechanical equilibrium (measure/equilibrium.h,
// docs/preparation.md "Equilibrium") of a packing read from a file, with the
// stress target it was held at from packing.h5's record.
#pragma once

#include <string>

#include "io/state_file.h"
#include "measure/equilibrium.h"
#include "measure/packing_measures.h"

namespace granpack {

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


}  // namespace granpack
