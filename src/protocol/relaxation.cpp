#include "protocol/relaxation.h"

#include <fmt/format.h>

#include "core/error.h"
#include "measure/equilibrium.h"

namespace granpack {

double current_unbalanced_force_ratio(const System& system) { return measure_packing(system).unbalanced_force_ratio; }

RelaxResult relax(System& system, const RelaxSettings& s, const RelaxObserver& observer) {
  if (!(s.time_step > 0.0)) throw InputError("relaxation needs a time step > 0");
  RelaxResult r;
  ForceSummary f;
  EnthalpyFireSettings fixed_cell;
  fixed_cell.cell = CellFreedom::Fixed;
  fixed_cell.time_step = s.time_step;
  EnthalpyFireState fire = EnthalpyFireState::start(fixed_cell);
  if (s.resume != nullptr) {
    r.steps = s.resume->steps;
    fire = s.resume->fire;
    f = s.resume->forces;
  } else {
    f = prime_forces(system);
  }
  for (;; ++r.steps) {
    if (r.steps % s.check_interval == 0 || r.steps >= s.max_steps) {
      if (s.at_check) s.at_check(RelaxProgress{r.steps, fire, f});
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
      if (r.steps >= s.max_steps) break;
    }
    f = s.method == Relaxer::Fire ? enthalpy_fire_step(system, fixed_cell, fire, f)
                                  : velocity_verlet_step(system, s.time_step, Mat3::Zero(), s.damping);
  }
  return r;
}

}  // namespace granpack
