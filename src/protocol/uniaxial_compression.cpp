#include "protocol/uniaxial_compression.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "protocol/relaxation.h"

namespace granpack {

namespace {

constexpr double kMinAxialIncrement = 1e-8;  // smallest increment (linear strain)

}  // namespace

UniaxialResult compress_uniaxially(System& system, const UniaxialSettings& s, const UniaxialObserver& observer) {
  if (s.axis < 0 || s.axis >= system.dim())
    throw InputError(fmt::format("uniaxial compression axis {}: must be one of the {} axes", s.axis, system.dim()));
  if (!(s.target_stress > 0.0)) throw InputError(fmt::format("uniaxial target stress {}: must be > 0", s.target_stress));
  if (!(s.time_step > 0.0)) throw InputError("uniaxial compression needs a time step > 0");
  if (!(s.strain_per_step > 0.0 && s.strain_per_step < 1e-3))
    throw InputError(fmt::format("uniaxial strain per step {}: must lie in (0, 1e-3)", s.strain_per_step));
  if (!(s.initial_increment > 0.0 && s.initial_increment < 0.1))
    throw InputError(fmt::format("uniaxial initial increment {}: must lie in (0, 0.1)", s.initial_increment));
  if (!(s.overshoot_factor > 1.0)) throw InputError(fmt::format("uniaxial overshoot factor {}: must be > 1", s.overshoot_factor));
  if (!(s.stage_force_tolerance > 0.0) || !(s.force_tolerance > 0.0))
    throw InputError("uniaxial compression: tolerances must be > 0");
  Mat3 unit = Mat3::Zero();
  unit(s.axis, s.axis) = 1.0;

  UniaxialResult r;
  auto budget = [&] { return s.max_steps > r.steps ? s.max_steps - r.steps : 0; };
  // `settles`: the relaxation may also end once p has settled (RelaxSettings::settle_window).
  auto relax_here = [&](System& sys, double tolerance, bool settles) {
    RelaxSettings rs;
    rs.time_step = s.time_step;
    rs.damping = s.damping;
    rs.force_tolerance = tolerance;
    rs.pressure_floor = 1e-3 * s.target_stress / system.dim();  // a gas: nothing left to relax
    rs.max_steps = budget();
    if (settles) settle_over_four_damping_times(rs, s.settle_tolerance);
    const RelaxResult rr = relax(sys, rs);
    r.steps += rr.steps;
    return rr;
  };

  double increment = s.initial_increment;
  while (!r.converged) {
    double axial = system.last_forces().stress(s.axis, s.axis);
    while (axial < s.target_stress && budget() > 0) {
      System trial = system;
      const auto n = static_cast<std::uint64_t>(std::ceil(increment / s.strain_per_step));
      const Mat3 de = -(increment / static_cast<double>(n)) * unit;
      for (std::uint64_t k = 0; k < n; ++k) velocity_verlet_step(trial, s.time_step, de, s.damping);
      r.steps += n;
      // A settled stage is not yet balanced: at the target it must relax to
      // the stage tolerance before it counts.
      if (relax_here(trial, s.stage_force_tolerance, true).settled &&
          trial.last_forces().stress(s.axis, s.axis) >= s.target_stress)
        relax_here(trial, s.stage_force_tolerance, false);
      const double relaxed = trial.last_forces().stress(s.axis, s.axis);
      const bool accept = !(relaxed > s.overshoot_factor * s.target_stress) || increment <= kMinAxialIncrement;
      if (observer) observer(r.steps, relaxed, accept);
      if (!accept) {
        increment = std::max(kMinAxialIncrement, increment / 4.0);
        ++r.rejected_increments;
        continue;
      }
      system = std::move(trial);
      axial = relaxed;
      r.axial_strain += increment;
      ++r.increments;
    }
    if (axial < s.target_stress) {
      r.diagnosis = fmt::format("step budget {} spent during the compression (relaxed axial stress {:.4g}, target {:.4g})",
                                s.max_steps, axial, s.target_stress);
      break;
    }
    // Balance; a frictional packing just above jamming may still creep and
    // unjam here: then the compression goes on.
    const RelaxResult rr = relax_here(system, s.force_tolerance, false);
    r.converged = rr.converged && !rr.unjammed;
    if (!r.converged && !rr.unjammed) {
      r.diagnosis = fmt::format("step budget {} spent in the final relaxation (unbalanced-force ratio {:.3g}, tolerance {:.3g})",
                                s.max_steps, rr.unbalanced_force_ratio, s.force_tolerance);
      break;
    }
    if (rr.unjammed) ++r.unjammed;
  }
  r.stress = system.last_forces().stress;
  r.unbalanced_force_ratio = current_unbalanced_force_ratio(system);
  return r;
}

}  // namespace granpack
