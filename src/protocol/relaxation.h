// Relaxation at fixed cell (the paper's second protocol, compress past
// jamming and relax; docs/preparation.md), and the relaxation between
// compression steps): damped dynamics (the paper's) or FIRE 2.0 at fixed
// cell (dynamics/enthalpy_fire.h with CellFreedom::Fixed; spins included
// where tangential forces act) until mechanical equilibrium, i.e. the
// force ratio (and the torque ratio where tangential forces act;
// measure/packing_measures.h, all grains) is below its tolerance. Below jamming a packing cannot carry load: the
// relaxation then ends "unjammed" once p falls below pressure_floor (point
// A of Fig. 3a: p and Z relax to zero). Balance is only declared when
// rattler removal leaves a rigid backbone.
#pragma once

#include <cstdint>
#include <functional>

#include "dynamics/enthalpy_fire.h"
#include "dynamics/integrator.h"

namespace granpack {

enum class Relaxer { Damped, Fire };

// Where a relaxation stands at one of its checks: all it needs to go on.
struct RelaxProgress {
  std::uint64_t steps = 0;
  EnthalpyFireState fire;
  ForceSummary forces;  // of the last step (the convergence test reads the pressure from it)
};

struct RelaxSettings {
  Relaxer method = Relaxer::Damped;
  double time_step = 0.0;         // dt [s] (FIRE's starting step)
  GlobalDamping damping;          // damped dynamics only
  double force_tolerance = 1e-5;  // on the force ratio and the torque ratio
  double pressure_floor = 0.0;    // [Pa]: below it the packing counts as unjammed
  std::uint64_t check_interval = 100;
  std::uint64_t max_steps = 1000000;
  // Checkpoints (protocol/checkpointing.h): at_check sees the progress at
  // the top of every check, before the check runs; a relaxation given
  // `resume` continues from such a point instead of starting afresh.
  std::function<void(const RelaxProgress&)> at_check;
  const RelaxProgress* resume = nullptr;
};

struct RelaxResult {
  std::uint64_t steps = 0;
  bool converged = false;  // balanced (or unjammed)
  bool unjammed = false;
  double unbalanced_force_ratio = 0.0;
  double pressure = 0.0;
};

using RelaxObserver = std::function<void(const System&, const ForceSummary&, double unbalanced)>;

RelaxResult relax(System& system, const RelaxSettings& settings, const RelaxObserver& observer = {});

// The unbalanced-force ratio of the current forces, rattlers excluded.
double current_unbalanced_force_ratio(const System& system);

}  // namespace granpack
