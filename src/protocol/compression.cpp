#include "protocol/compression.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace granpack {

namespace {

// mean |F_i| over grains with contacts / mean contact force (a cheap form of
// the unbalanced-force ratio of measure/, without rattler removal: grains
// without contacts carry no force and are left out).
double quick_unbalanced_ratio(const System& system, const ForceSummary& f) {
  if (f.contacts == 0) return INFINITY;
  const auto& force = system.particles().force;
  double sum = 0.0;
  for (const auto& v : force) sum += v.norm();
  return (sum / static_cast<double>(force.size())) / (system.sum_contact_force() / static_cast<double>(f.contacts));
}

}  // namespace

CompressionResult compress_to_pressure(System& system, const CompressionSettings& s, const StepObserver& observer) {
  if (!(s.target_pressure > 0.0)) throw InputError(fmt::format("target pressure p = {}: must be > 0", s.target_pressure));
  if (!(s.time_step > 0.0)) throw InputError("compression needs a time step > 0");
  if (!(s.max_strain_per_step > 0.0 && s.max_strain_per_step < 0.01))
    throw InputError(fmt::format("compression strain per step = {}: must lie in (0, 0.01)", s.max_strain_per_step));
  const int dim = system.dim();
  Mat3 unit = Mat3::Identity();
  if (dim == 2) unit(2, 2) = 0.0;

  CompressionResult r;
  ForceSummary f = prime_forces(system);
  for (; r.steps < s.max_steps; ++r.steps) {
    const double excess = (f.pressure(dim) - s.target_pressure) / s.target_pressure;
    if (s.check_interval > 0 && r.steps % s.check_interval == 0) {
      r.unbalanced_force_ratio = quick_unbalanced_ratio(system, f);
      if (observer) observer(system, f);
      if (std::abs(excess) < s.pressure_tolerance && r.unbalanced_force_ratio < s.force_tolerance) {
        r.converged = true;
        break;
      }
    }
    const double strain = std::clamp(s.max_strain_per_step * excess, -s.max_strain_per_step, s.max_strain_per_step);
    f = velocity_verlet_step(system, s.time_step, strain * unit, s.damping);
  }
  r.pressure = f.pressure(dim);
  return r;
}

}  // namespace granpack
