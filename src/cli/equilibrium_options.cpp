#include "cli/equilibrium_options.h"

#include <fmt/format.h>

#include <cfloat>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace granpack::cli {

namespace {

// A CLI11 check: a number in (0, upper] (NaN and infinity refused); `name`
// shows in --help, `allowed` in the error.
CLI::Validator number_in(double upper, const std::string& name, const std::string& allowed) {
  return CLI::Validator(
      [upper, allowed](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !(v > 0.0 && v <= upper)) return fmt::format("{}: must be {}", text, allowed);
        return {};
      },
      name);
}

}  // namespace

void EquilibriumOptions::add_to(CLI::App& cmd) {
  const CLI::Validator positive = number_in(DBL_MAX, "POSITIVE", "a finite number > 0");
  cmd.add_option("--pressure-tolerance", tolerances.pressure,
                 "equilibrium: |p - p_t| / p_t at most this (when the packing records a target p_t)")
      ->check(positive)
      ->capture_default_str();
  cmd.add_option("--force-tolerance", tolerances.force, "equilibrium: force ratio (all grains) at most this")
      ->check(positive)
      ->capture_default_str();
  cmd.add_option("--torque-tolerance", tolerances.torque, "equilibrium: torque ratio (all grains, frictional) at most this")
      ->check(positive)
      ->capture_default_str();
  cmd.add_option("--backbone-floor", tolerances.min_backbone_fraction,
                 "equilibrium: smallest fraction of non-rattlers that makes a rigid backbone")
      ->check(number_in(1.0, "(0,1]", "a number in (0, 1]"))
      ->capture_default_str();
}

nlohmann::json EquilibriumOptions::to_json() const {
  return {{"pressure_tolerance", tolerances.pressure},
          {"force_tolerance", tolerances.force},
          {"torque_tolerance", tolerances.torque},
          {"backbone_floor", tolerances.min_backbone_fraction}};
}

void EquilibriumOptions::from_json(const nlohmann::json& j) {
  tolerances.pressure = j.at("pressure_tolerance");
  tolerances.force = j.at("force_tolerance");
  tolerances.torque = j.at("torque_tolerance");
  tolerances.min_backbone_fraction = j.at("backbone_floor");
  tolerances.validate();
}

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

std::string verdict_line(const std::string& command, const EquilibriumVerdict& verdict) {
  return verdict.at_equilibrium ? fmt::format("{}: at equilibrium", command)
                                : fmt::format("{}: NOT at equilibrium: {}", command, verdict.summary());
}

}  // namespace granpack::cli
