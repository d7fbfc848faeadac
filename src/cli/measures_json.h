// PackingMeasures as the JSON fields DESIGN.md names (SI units in names or
// in the "units" table), shared by every command that reports a packing.
#pragma once

#include <nlohmann/json.hpp>

#include "measure/packing_measures.h"

namespace granpack::cli {

nlohmann::json measures_json(const System& system, const PackingMeasures& m);

}  // namespace granpack::cli
