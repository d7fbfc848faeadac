#include "cli/equilibrium_options.h"

#include <fmt/format.h>

#include <cfloat>
#include <cstdlib>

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

void to_json(nlohmann::json& j, const EquilibriumOptions& o) {
  const EquilibriumTolerances& t = o.tolerances;
  j = {{"pressure_tolerance", t.pressure}, {"force_tolerance", t.force}, {"torque_tolerance", t.torque},
       {"backbone_floor", t.min_backbone_fraction}};
}

void from_json(const nlohmann::json& j, EquilibriumOptions& o) {
  EquilibriumTolerances& t = o.tolerances;
  j.at("pressure_tolerance").get_to(t.pressure);
  j.at("force_tolerance").get_to(t.force);
  j.at("torque_tolerance").get_to(t.torque);
  j.at("backbone_floor").get_to(t.min_backbone_fraction);
  t.validate();
}

std::string verdict_line(const std::string& command, const EquilibriumVerdict& verdict) {
  return verdict.at_equilibrium ? fmt::format("{}: at equilibrium", command)
                                : fmt::format("{}: NOT at equilibrium: {}", command, verdict.summary());
}

}  // namespace granpack::cli
