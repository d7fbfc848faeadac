#include "protocol/rest_polish.h"

#include <chrono>
#include <cmath>

#include "dynamics/integrator.h"
#include "measure/packing_measures.h"
#include "protocol/enthalpy_minimization.h"
#include "protocol/newton_polish.h"

namespace granpack {

RestPolish rest_as_given(const System& system, const RestPolishSettings& s) {
  const PackingMeasures m = measure_packing(system);
  RestPolish out;
  out.force_ratio_before = out.force_ratio_after = m.unbalanced_force_ratio;
  out.pressure_before = out.pressure_after = m.pressure;
  out.applies = !system.law().has_tangential() && std::isfinite(m.unbalanced_force_ratio) &&
                m.unbalanced_force_ratio > s.force_tolerance;
  return out;
}

RestPolish polish_to_rest(System& system, const RestPolishSettings& s) {
  const auto t0 = std::chrono::steady_clock::now();
  prime_forces(system);
  RestPolish out = rest_as_given(system, s);
  if (!out.applies) return out;
  const double pressure = out.pressure_before;

  NewtonSettings ns;
  ns.target_pressure = pressure;  // enters only through the volume term, which a fixed cell holds
  ns.cell = CellFreedom::Fixed;
  ns.force_tolerance = s.force_tolerance;
  const PolishOutcome po = newton_with_fire_fallback(
      system, ns, s.first_fire_tolerance,
      [&](double tolerance, const NewtonResult*, const PolishProgress&) {
        EnthalpyMinimizationSettings ms;
        ms.fire.target_pressure = pressure;
        ms.fire.cell = CellFreedom::Fixed;
        ms.fire.time_step = s.time_step;
        ms.force_tolerance = tolerance;
        ms.max_iterations = s.max_fire_iterations;
        const EnthalpyMinimizationResult mr = minimize_enthalpy(system, ms);
        out.fire_iterations += mr.iterations;
        if (!mr.converged) out.diagnosis = "FIRE at fixed cell: " + mr.diagnosis;
        return mr.converged;
      },
      [&](const NewtonIteration&) { ++out.newton_iterations; });
  prime_forces(system);
  const PackingMeasures after = measure_packing(system);
  out.converged = po.converged;
  if (!po.fire_failed && !po.converged) out.diagnosis = po.diagnosis;
  out.round_off_floor = po.last.at_floor ? po.last.floor : 0.0;
  out.force_ratio_after = after.unbalanced_force_ratio;
  out.pressure_after = after.pressure;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace granpack
