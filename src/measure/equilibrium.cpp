#include "measure/equilibrium.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"

namespace granpack {

void EquilibriumTolerances::validate() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(fmt::format("{} tolerance = {}: must be a finite number > 0", what, v));
  };
  positive(pressure, "pressure");
  positive(force, "force");
  positive(torque, "torque");
  if (!(min_backbone_fraction > 0.0 && min_backbone_fraction <= 1.0))
    throw InputError(fmt::format("backbone fraction floor = {}: must lie in (0, 1]", min_backbone_fraction));
}

const EquilibriumCriterion* EquilibriumVerdict::find(std::string_view name) const {
  for (const auto& c : criteria)
    if (c.name == name) return &c;
  return nullptr;
}

std::string EquilibriumVerdict::summary() const {
  if (at_equilibrium) return "equilibrium";
  std::string out;
  for (const auto& r : reasons) out += (out.empty() ? "" : "; ") + r;
  return out;
}

EquilibriumVerdict equilibrium_verdict(const System& system, const PackingMeasures& m, std::optional<double> target_pressure,
                                       const EquilibriumTolerances& t, int target_axis) {
  EquilibriumVerdict v;
  auto add = [&](std::string name, double value, double limit, bool at_most, const std::string& why) {
    const bool ok = at_most ? value <= limit : value >= limit;  // NaN fails both
    v.criteria.push_back({std::move(name), value, limit, at_most, ok});
    if (!ok) v.reasons.push_back(why);
    return ok;
  };
  const int dim = system.dim();
  const bool frictional = system.law().has_tangential();
  if (target_pressure && target_axis >= 0) {
    const double axial = m.stress(target_axis, target_axis);
    const double deviation = std::abs(axial - *target_pressure) / *target_pressure;
    add("axial_stress", deviation, t.pressure, true,
        fmt::format("|sigma_aa - p_t|/p_t = {:.3g} above its tolerance {:.3g} (sigma_aa = {:.6g} on axis {}, p_t = {:.6g})",
                    deviation, t.pressure, axial, target_axis, *target_pressure));
  } else if (target_pressure) {
    const double deviation = std::abs(m.pressure - *target_pressure) / *target_pressure;
    add("pressure", deviation, t.pressure, true,
        fmt::format("|p - p_t|/p_t = {:.3g} above its tolerance {:.3g} (p = {:.6g}, p_t = {:.6g})", deviation, t.pressure,
                    m.pressure, *target_pressure));
  }
  add("force_ratio", m.unbalanced_force_ratio, t.force, true,
      m.coordination.contacts == 0
          ? std::string("no contacts: the force ratio is undefined")
          : fmt::format("force ratio {:.3g} above its tolerance {:.3g}", m.unbalanced_force_ratio, t.force));
  if (frictional)
    add("torque_ratio", m.torque_ratio, t.torque, true,
        fmt::format("torque ratio {:.3g} above its tolerance {:.3g}", m.torque_ratio, t.torque));
  const double n = static_cast<double>(system.size());
  const double kept = n - static_cast<double>(m.coordination.rattlers);
  const bool fraction_ok =
      add("backbone_fraction", kept / n, t.min_backbone_fraction, false,
          fmt::format("no rigid backbone: {:.3g} of the grains are non-rattlers, below the floor {:.3g}", kept / n,
                      t.min_backbone_fraction));
  const double z_iso = frictional ? dim + 1 : 2 * dim;
  const double z_floor = kept > 0.0 ? z_iso - 2.0 * dim / kept : z_iso;
  const bool z_ok = add("Z_nonrattler", m.coordination.Z_nonrattler, z_floor, false,
                        fmt::format("Z without rattlers {:.4g} below the isostatic floor {:.4g} ({} - 2D/N_nr)",
                                    m.coordination.Z_nonrattler, z_floor, frictional ? "D + 1" : "2D"));
  v.has_backbone = fraction_ok && z_ok;
  v.at_equilibrium = v.reasons.empty();
  return v;
}

}  // namespace granpack
