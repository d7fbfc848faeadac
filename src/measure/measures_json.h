// PackingMeasures and the equilibrium verdict as JSON fields (SI units in
// names or in the "units" table), shared by every command that reports a
// packing. Non-finite numbers (the force ratio of a state without
// contacts) are written as null.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "measure/equilibrium.h"
#include "measure/packing_measures.h"
#include "measure/structure.h"

namespace granpack {

// The measures, with the packing's structure (measure/structure.h): "structure"
// ("amorphous", "crystalline" or "not measured") and "order" (structure_json).
nlohmann::json measures_json(const System& system, const PackingMeasures& m);

// The order parameters, the crystal-like fraction and the thresholds that define them.
nlohmann::json structure_json(const Structure& s);
std::string structure_word(const Structure& s);

// {"value", "limit", "relation": "<=" | ">=", "ok"}
nlohmann::json criterion_json(const EquilibriumCriterion& c);

// {"verdict": "equilibrium" | "not at equilibrium", "at_equilibrium",
//  "has_backbone", "criteria": {name: criterion_json}, "reasons": [...]}
nlohmann::json equilibrium_json(const EquilibriumVerdict& v);

}  // namespace granpack
