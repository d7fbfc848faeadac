// Isotropic compression to a target pressure under the paper's servo,
// Eq. (28):
// d(eps)/dt = g (p - p_t), tension positive, so the cell shrinks while
// p < p_t and expands when p > p_t. The strain per step is bounded by
// max_strain_per_step, which is also the compression rate of the dilute
// gas (p = 0): g = max_strain_per_step / (p_t dt). Grains follow the
// affine flow and relax under the global damping. The run ends when
// |p - p_t| / p_t and the unbalanced-force ratio are both below their
// tolerances (checked every check_interval steps), or at max_steps.
// This is the building block of `prepare` and of `bench`'s packing.
#pragma once

#include <cstdint>
#include <functional>

#include "dynamics/integrator.h"

namespace granpack {

struct CompressionSettings {
  double target_pressure = 1e5;        // p_t [Pa] (2D: [N/m])
  double max_strain_per_step = 1e-5;   // bound on |de| per step
  double time_step = 0.0;              // dt [s]
  GlobalDamping damping;
  double pressure_tolerance = 1e-3;    // on |p - p_t| / p_t
  double force_tolerance = 1e-5;       // on the unbalanced-force ratio
  std::uint64_t check_interval = 100;
  std::uint64_t max_steps = 1000000;
};

struct CompressionResult {
  std::uint64_t steps = 0;
  bool converged = false;
  double pressure = 0.0;
  double unbalanced_force_ratio = 0.0;
};

// Observer called at every check with the step's force summary.
using StepObserver = std::function<void(const System&, const ForceSummary&)>;

CompressionResult compress_to_pressure(System& system, const CompressionSettings& settings, const StepObserver& observer = {});

}  // namespace granpack
