// Blow-up detection (docs/robustness.md). While a StepMonitor is active
// (ScopedStepMonitor), every velocity-Verlet step reports to it:
//   each step (free: read off the step's ForceSummary, which the force loop
//   fills anyway): a non-finite stress (a NaN or inf in any contact force
//   propagates into the Love–Weber sum), or a half overlap beyond
//   max_overlap_ratio of the smaller radius;
//   every check_interval steps (one O(N + contacts) pass, ~0.1 % of the
//   steps' cost at the default 1000): non-finite positions, velocities,
//   spins or forces, and growth of the kinetic + elastic energy by more than
//   energy_growth between two checks with no drive in between (the cell
//   unchanged: damped or FIRE dynamics at fixed cell can only lose energy,
//   up to Verlet's bounded O((dt omega)^2) fluctuation).
// A failure throws BlowUpError (a PhysicsError: exit 1) with a diagnosis
// that names the grain, the contact and the time step the stiffest contact
// seen in the good steps allows (dynamics/time_step.h); an overlap beyond
// the limit at a step that was stable (dt omega below
// kStableStepTimesFrequency) says that the load, not the step, is too large.
#pragma once

#include <cstdint>

#include "core/error.h"
#include "dynamics/system.h"

namespace granpack {

// Half of velocity Verlet's stability edge dt omega = 2.
inline constexpr double kStableStepTimesFrequency = 1.0;

struct BlowUpLimits {
  // Half overlap xi / min(R_i, R_j). 0.1 is ~5 times the largest overlap of
  // a Hertz packing at 100 MPa (xi/R ~ (p/E)^(2/3) ~ 0.02 for glass) and
  // where Hertz theory stops holding (contact radius sqrt(R xi) ~ R/3).
  double max_overlap_ratio = 0.1;
  std::uint64_t check_interval = 1000;  // steps between full checks
  double energy_growth = 2.0;           // factor between two undriven checks
  // Test hook (docs/robustness.md): the process SIGKILLs itself after its
  // k-th monitored step (a dynamics step or a Newton solve; 0: never);
  // set from GRANPACK_TEST_KILL_AT_STEP by the commands.
  std::uint64_t kill_at_step = 0;
};

class BlowUpError : public PhysicsError {
 public:
  using PhysicsError::PhysicsError;
};

class StepMonitor {
 public:
  explicit StepMonitor(const BlowUpLimits& limits);
  const BlowUpLimits& limits() const { return limits_; }

  // Called by velocity_verlet_step after each step.
  void after_step(const System& system, const ForceSummary& forces, double dt);
  // Called by the Newton polish after each linear solve, failed or not:
  // it counts as a monitored step for the kill hook, so that a test can
  // kill the polish between its factorisations.
  void after_newton_solve();
  // The full check, now (before a checkpoint is written, so that a
  // checkpoint never holds a blown-up state).
  void check_state(const System& system);

 private:
  // overlap: the failure is the overlap limit (its advice then depends on whether the step was stable).
  [[noreturn]] void fail(const System& system, const std::string& what, bool overlap = false) const;
  void full_check(const System& system, bool scheduled);

  BlowUpLimits limits_;
  std::uint64_t steps_seen_ = 0;
  double dt_ = 0.0;
  double max_good_frequency2_ = 0.0;  // stiffest contact over the steps that passed
  bool have_energy_ = false;
  double last_energy_ = 0.0, max_energy_ = 0.0;
  std::uint64_t last_check_step_ = 0;
  Mat3 last_cell_ = Mat3::Zero();
};

// The monitor velocity_verlet_step reports to (nullptr: none).
StepMonitor* active_step_monitor();

// Makes `monitor` the active one for its lifetime.
class ScopedStepMonitor {
 public:
  explicit ScopedStepMonitor(StepMonitor& monitor);
  ~ScopedStepMonitor();
  ScopedStepMonitor(const ScopedStepMonitor&) = delete;
  ScopedStepMonitor& operator=(const ScopedStepMonitor&) = delete;

 private:
  StepMonitor* previous_;
};

}  // namespace granpack
