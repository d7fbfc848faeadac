#include "protocol/relaxation.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "measure/equilibrium.h"

namespace granpack {

BalanceRatios current_balance(const System& system) {
  const PackingMeasures m = measure_packing(system);
  return {m.unbalanced_force_ratio, m.torque_ratio};
}

void settle_over_four_damping_times(RelaxSettings& rs, double tolerance) {
  if (!(rs.damping.translational > 0.0) || !(rs.time_step > 0.0))
    throw InputError("a settle window needs a damping rate > 0 and a time step > 0");
  const double steps = 4.0 / (rs.damping.translational * rs.time_step);
  // (1 - 1e-12): a window of exactly n checks, up to round-off, stays n.
  const auto checks = static_cast<std::uint64_t>(std::ceil((1.0 - 1e-12) * steps / static_cast<double>(rs.check_interval)));
  rs.settle_window = std::max<std::uint64_t>(1, checks) * rs.check_interval;
  rs.settle_tolerance = tolerance;
}

RelaxResult relax(System& system, const RelaxSettings& s, const RelaxObserver& observer) {
  if (!(s.time_step > 0.0)) throw InputError("relaxation needs a time step > 0");
  if (s.settle_window % s.check_interval != 0 || !(s.settle_tolerance > 0.0))
    throw InputError(fmt::format("relaxation: settle window {} must be a multiple of the check interval {}, and its "
                                 "tolerance {} > 0",
                                 s.settle_window, s.check_interval, s.settle_tolerance));
  RelaxResult r;
  double settle_reference = 0.0;
  ForceSummary f;
  EnthalpyFireSettings fixed_cell;
  fixed_cell.cell = CellFreedom::Fixed;
  fixed_cell.time_step = s.time_step;
  EnthalpyFireState fire = EnthalpyFireState::start(fixed_cell);
  if (s.resume != nullptr) {
    r.steps = s.resume->steps;
    fire = s.resume->fire;
    f = s.resume->forces;
    settle_reference = s.resume->settle_reference;
  } else {
    f = prime_forces(system);
  }
  for (;; ++r.steps) {
    if (r.steps % s.check_interval == 0 || r.steps >= s.max_steps) {
      if (s.at_check) s.at_check(RelaxProgress{r.steps, fire, f, settle_reference});
      const PackingMeasures m = measure_packing(system);
      r.pressure = f.pressure(system.dim());
      r.unbalanced_force_ratio = m.unbalanced_force_ratio;
      if (observer) observer(system, f, r.unbalanced_force_ratio);
      // Unjammed: the load has relaxed away. Balanced: a rigid backbone
      // exists (measure/equilibrium.h) and no grain carries a net force or torque.
      if (r.pressure <= s.pressure_floor) {
        r.unjammed = r.converged = true;
        break;
      }
      const bool has_backbone = equilibrium_verdict(system, m, std::nullopt, EquilibriumTolerances{}).has_backbone;
      if (has_backbone && r.unbalanced_force_ratio < s.force_tolerance && m.torque_ratio < s.force_tolerance) {
        r.converged = true;
        break;
      }
      if (s.settle_window > 0 && r.steps % s.settle_window == 0) {
        if (r.steps > 0 && std::abs(r.pressure - settle_reference) <= s.settle_tolerance * std::abs(r.pressure)) {
          r.settled = true;
          break;
        }
        settle_reference = r.pressure;
      }
      if (r.steps >= s.max_steps) break;
    }
    f = s.method == Relaxer::Fire ? enthalpy_fire_step(system, fixed_cell, fire, f)
                                  : velocity_verlet_step(system, s.time_step, Mat3::Zero(), s.damping);
  }
  return r;
}

}  // namespace granpack
