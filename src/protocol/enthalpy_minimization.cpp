#include "protocol/enthalpy_minimization.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dynamics/integrator.h"
#include "protocol/newton_polish.h"

namespace granpack {

namespace {

// Adds the check's force ratio to the window under way; at the window's end
// compares its geometric mean with the one before (see the header).
bool stalled(FireStall& stall, std::uint64_t iteration, double force_ratio, const EnthalpyMinimizationSettings& s) {
  if (stall.checks == 0) stall.window_start = iteration;
  stall.log_sum += std::log(std::max(force_ratio, std::numeric_limits<double>::min()));
  ++stall.checks;
  if (iteration - stall.window_start < s.stall_window) return false;
  const double mean_log = stall.log_sum / static_cast<double>(stall.checks);
  const bool no_progress = mean_log > std::log(0.5) + stall.previous_mean_log;
  stall = {.previous_mean_log = mean_log};
  return no_progress && mean_log <= std::log(s.stall_ceiling);
}

}  // namespace

EnthalpyMinimizationResult minimize_enthalpy(System& system, const EnthalpyMinimizationSettings& s,
                                             const MinimizationObserver& observer) {
  s.fire.validate();
  EnthalpyMinimizationResult r;
  EnthalpyFireState st = s.resume ? *s.resume : EnthalpyFireState::start(s.fire);
  ForceSummary f = s.resume_forces ? *s.resume_forces : prime_forces(system);
  FireStall stall = s.resume_stall ? *s.resume_stall : FireStall{};
  const std::uint64_t first = st.iteration;
  for (;;) {
    if ((st.iteration - first) % s.check_interval == 0 || st.iteration >= s.max_iterations) {
      if (s.at_check) s.at_check(st, f, stall);
      const PackingMeasures m = measure_packing(system);
      r.iterations = st.iteration;
      r.pressure = m.pressure;
      r.force_ratio = m.unbalanced_force_ratio;
      r.torque_ratio = m.torque_ratio;
      r.stress_deviation = stress_deviation(m.stress, s.fire.target_pressure, s.fire.cell, system.dim());
      if (observer) observer(st.iteration, m);
      if (r.force_ratio <= s.force_tolerance && r.torque_ratio <= s.force_tolerance && r.stress_deviation <= s.stress_tolerance) {
        r.converged = true;
        return r;
      }
      if (s.stall_window > 0 && stalled(stall, st.iteration, r.force_ratio, s)) {
        r.stalled = true;
        r.diagnosis = fmt::format("FIRE stalled: over the last {} iterations the mean force ratio, {:.3g} (tolerance {:.3g}), "
                                  "did not fall to half that of the {} before",
                                  s.stall_window, std::exp(stall.previous_mean_log), s.force_tolerance, s.stall_window);
        return r;
      }
      if (st.negatives_in_row > s.max_negative_steps) {
        r.diagnosis = fmt::format("FIRE stuck: the power stayed negative for {} iterations (force ratio {:.3g}, stress "
                                  "deviation {:.3g})",
                                  st.negatives_in_row, r.force_ratio, r.stress_deviation);
        return r;
      }
      if (st.iteration >= s.max_iterations) {
        r.diagnosis = fmt::format("step budget spent in the enthalpy minimisation after {} FIRE iterations: force ratio "
                                  "{:.3g}, torque ratio {:.3g} (tolerance {:.3g}), stress deviation {:.3g} (tolerance {:.3g})",
                                  st.iteration, r.force_ratio, r.torque_ratio, s.force_tolerance, r.stress_deviation,
                                  s.stress_tolerance);
        return r;
      }
    }
    f = enthalpy_fire_step(system, s.fire, st, f);
  }
}

}  // namespace granpack
