#include "measure/recorded_verdict.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>


namespace granpack {

namespace {

struct StressTarget {
  double value = 0.0;  // [Pa] (2D: N/m)
  int axis = -1;       // -1: the pressure; else sigma_aa on this axis
};

std::optional<StressTarget> recorded_target(const io::RunRecord& record, const std::string& file, int dim) {
  if (record.protocol.empty()) return std::nullopt;
  const nlohmann::json protocol = nlohmann::json::parse(record.protocol, nullptr, false);
  if (!protocol.is_object()) throw InputError(fmt::format("{}: record protocol is not a JSON object: '{}'", file, record.protocol));
  if (!protocol.contains("p_target")) return std::nullopt;
  auto text = [&](const char* key) {
    return protocol.contains(key) && protocol.at(key).is_string() ? protocol.at(key).get<std::string>() : std::string();
  };
  const bool uniaxial_cell = text("cell") == "uniaxial";
  const std::string name = text("protocol");
  if (name == "relax" || (name == "uniaxial" && !uniaxial_cell)) return std::nullopt;
  const nlohmann::json& p = protocol.at("p_target");
  if (!p.is_number() || !(p.get<double>() > 0.0) || !std::isfinite(p.get<double>()))
    throw InputError(fmt::format("{}: record protocol p_target = {}: must be a pressure > 0", file, p.dump()));
  return StressTarget{p.get<double>(), uniaxial_cell ? dim - 1 : -1};
}

}  // namespace

EquilibriumVerdict recorded_verdict(const System& system, const PackingMeasures& m, const io::RunRecord& record,
                                    const std::string& file, const EquilibriumTolerances& tolerances) {
  const std::optional<StressTarget> t = recorded_target(record, file, system.dim());
  return equilibrium_verdict(system, m, t ? std::optional<double>(t->value) : std::nullopt, tolerances, t ? t->axis : -1);
}

}  // namespace granpack
