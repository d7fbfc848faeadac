// Preparation of a jammed packing at a target pressure (SPEC §4, the
// paper's "reference state: numerical protocol").
//
// Stage 1, quasi-static compression: starting from a random gas, the cell is
// compressed in increments (each applied at a constant strain rate, then
// relaxed at fixed cell). Below jamming the relaxation returns p and Z to
// zero (point A of Fig. coord a); above it p > 0. The increment follows the
// Hertz scaling p^(2/3) ~ (phi - phi_J) once two jammed points exist, and an
// increment that overshoots p_t by more than overshoot_factor is undone and
// retried smaller, so the packing reaches p_t from below.
// Stage 2:
//   servo:  d(eps)/dt = g (p - p_t) with the damped dynamics (FIRE: fixed-cell
//           relaxations alternating with cell corrections from the measured
//           bulk stiffness) until |p - p_t| / p_t and the unbalanced-force
//           ratio are both below tolerance;
//   relax:  relaxation at fixed cell without servo (p ends near, not at, p_t).
// Tangential forces (alpha k_t, mu_f) are on throughout with `frictional`.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "protocol/checkpointing.h"
#include "protocol/relaxation.h"

namespace granpack {

enum class PrepProtocol { Servo, Relax };

struct PreparationSettings {
  double target_pressure = 1e5;        // p_t [Pa] (2D: N/m)
  PrepProtocol protocol = PrepProtocol::Servo;
  Relaxer relaxer = Relaxer::Damped;   // FIRE only for frictionless preparation
  double time_step = 0.0;              // dt [s]
  GlobalDamping damping;               // of the damped dynamics [1/s]
  double compression_rate = 0.0;       // strain rate of the compression increments [1/s]
  double initial_increment = 5e-3;     // first compression increment (linear strain)
  double overshoot_factor = 2.0;       // an increment may overshoot p_t by this factor
  double stage_force_tolerance = 1e-3; // relaxation between increments...
  std::uint64_t stage_max_steps = 20000;  // ...and its longest duration
  double pressure_tolerance = 1e-3;    // final |p - p_t| / p_t (servo)
  double force_tolerance = 1e-5;       // final unbalanced-force ratio
  double servo_closure_per_step = 2e-3;  // fraction of the pressure gap the servo closes per step
  std::uint64_t max_steps = 5000000;   // budget over all stages
};

struct TrajectoryPoint {
  std::uint64_t step;
  std::string stage;  // "compress", "relaxed", "servo", "final"
  double pressure, phi, Z, Z_nonrattler, unbalanced_force_ratio;
};

struct PreparationResult {
  bool converged = false;
  std::string diagnosis;   // why it did not converge
  std::uint64_t steps = 0;
  double pressure = 0.0, unbalanced_force_ratio = 0.0;
  std::uint64_t compression_increments = 0, rejected_increments = 0;
  std::vector<TrajectoryPoint> trajectory;
};

using PreparationObserver = std::function<void(const TrajectoryPoint&)>;

// What a checkpoint of a preparation holds beside its live state.
struct PreparationResume {
  nlohmann::json progress;              // protocol/preparation_progress.h
  std::map<std::string, System> extras;  // e.g. "accepted" during a trial increment
};

// Drives `system` (a gas, or any packing) to the target; the law it holds
// decides whether the grains are frictional. With `checkpoints`, offers a
// checkpoint at every safe point; with `resume` (and `system` the
// checkpoint's live state) continues a checkpointed run exactly where it
// was, first replaying the trajectory so far to the observer.
PreparationResult prepare_packing(System& system, const PreparationSettings& settings,
                                  const PreparationObserver& observer = {}, CheckpointSink* checkpoints = nullptr,
                                  PreparationResume* resume = nullptr);

}  // namespace granpack
