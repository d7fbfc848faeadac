// JSON for protocol progress in checkpoints (io/checkpoint_sink.h).
// Doubles round-trip exactly through nlohmann's shortest representation;
// non-finite values, which JSON lacks, are written as strings.
#pragma once

#include <nlohmann/json.hpp>

#include "dynamics/enthalpy_fire.h"
#include "dynamics/system.h"

namespace granpack {

nlohmann::json number_json(double x);
double number_from(const nlohmann::json& j);

nlohmann::json mat3_json(const Mat3& m);
Mat3 mat3_from(const nlohmann::json& j);

nlohmann::json forces_json(const ForceSummary& f);
ForceSummary forces_from(const nlohmann::json& j);

nlohmann::json fire_json(const EnthalpyFireState& s);
EnthalpyFireState fire_from(const nlohmann::json& j);

}  // namespace granpack
