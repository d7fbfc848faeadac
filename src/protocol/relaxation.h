// Relaxation at fixed cell (the paper's second protocol, compress past
// jamming and relax; docs/preparation.md), and the relaxation between
// compression steps): damped dynamics (the paper's) or FIRE 2.0 at fixed
// cell (dynamics/enthalpy_fire.h with CellFreedom::Fixed; spins included
// where tangential forces act) until mechanical equilibrium, i.e. the
// force ratio (and the torque ratio where tangential forces act;
// measure/packing_measures.h, all grains) is below its tolerance. Below jamming a packing cannot carry load: the
// relaxation then ends "unjammed" once p falls below pressure_floor (point
// A of Fig. 3a: p and Z relax to zero). Balance is only declared when
// rattler removal leaves a rigid backbone. A relaxation between
// compression increments only has to tell where the pressure goes: given a
// settle window it also ends "settled" once the pressure has stopped
// changing (see RelaxSettings::settle_tolerance).
#pragma once

#include <algorithm>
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
  double settle_reference = 0.0;  // the pressure at the last settle-window boundary [Pa]
};

struct RelaxSettings {
  Relaxer method = Relaxer::Damped;
  double time_step = 0.0;         // dt [s] (FIRE's starting step)
  GlobalDamping damping;          // damped dynamics only
  double force_tolerance = 1e-5;  // on the force ratio and the torque ratio
  double pressure_floor = 0.0;    // [Pa]: below it the packing counts as unjammed
  std::uint64_t check_interval = 100;
  // settle_window > 0 (a multiple of check_interval): the relaxation also
  // ends, "settled", when p changed by at most settle_tolerance p over the
  // last settle_window steps (a stage of a compression: the increment's
  // outcome is known; docs/preparation.md "The paper's protocol").
  std::uint64_t settle_window = 0;
  double settle_tolerance = 1e-2;
  std::uint64_t max_steps = 1000000;
  // Checkpoints (io/checkpoint_sink.h): at_check sees the progress at
  // the top of every check, before the check runs; a relaxation given
  // `resume` continues from such a point instead of starting afresh.
  std::function<void(const RelaxProgress&)> at_check;
  const RelaxProgress* resume = nullptr;
};

struct RelaxResult {
  std::uint64_t steps = 0;
  bool converged = false;  // balanced (or unjammed)
  bool unjammed = false;
  bool settled = false;    // ended on the settle window, not balanced
  double unbalanced_force_ratio = 0.0;
  double pressure = 0.0;
};

using RelaxObserver = std::function<void(const System&, const ForceSummary&, double unbalanced)>;

RelaxResult relax(System& system, const RelaxSettings& settings, const RelaxObserver& observer = {});

// Lets the relaxation end once p has settled within `tolerance` over a
// window of four damping times of rs.damping (the kinetic energy falls by
// e^-8 in it), rounded up to whole checks.
void settle_over_four_damping_times(RelaxSettings& rs, double tolerance);

// The force ratio and the torque ratio of the current forces (all grains,
// measure/packing_measures.h; the torque ratio is 0 without tangential forces).
struct BalanceRatios {
  double force = 0.0, torque = 0.0;
  double worst() const { return std::max(force, torque); }
};
BalanceRatios current_balance(const System& system);
inline double current_unbalanced_force_ratio(const System& system) { return current_balance(system).force; }

}  // namespace granpack
