#include "protocol/relaxation.h"

#include <fmt/format.h>

#include "core/error.h"
#include "dynamics/fire.h"
#include "measure/packing_measures.h"

namespace granpack {

double current_unbalanced_force_ratio(const System& system) { return measure_packing(system).unbalanced_force_ratio; }

RelaxResult relax(System& system, const RelaxSettings& s, const RelaxObserver& observer) {
  if (!(s.time_step > 0.0)) throw InputError("relaxation needs a time step > 0");
  if (s.method == Relaxer::Fire && system.law().has_tangential())
    throw InputError("FIRE relaxes frictionless stages only: use the damped dynamics with tangential forces");
  RelaxResult r;
  ForceSummary f;
  FireState fire(s.time_step);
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
      // Unjammed: the load has relaxed away. Balanced: the grains that keep
      // enough contacts after rattler removal (the rigid backbone, which must
      // exist) carry no net force.
      if (r.pressure <= s.pressure_floor) {
        r.unjammed = r.converged = true;
        break;
      }
      const bool has_backbone = m.coordination.rattlers < system.size();
      if (has_backbone && r.unbalanced_force_ratio < s.force_tolerance) {
        r.converged = true;
        break;
      }
      if (r.steps >= s.max_steps) break;
    }
    f = s.method == Relaxer::Fire ? fire_step(system, fire) : velocity_verlet_step(system, s.time_step, Mat3::Zero(), s.damping);
  }
  return r;
}

}  // namespace granpack
