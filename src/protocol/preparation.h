// Preparation of a jammed packing at a target pressure (docs/preparation.md,
// the paper's "reference state: numerical protocol").
//
// relaxer fire, protocol servo (the default): the enthalpy H = U + p_t V is
// minimised from the gas over the grains and the cell with FIRE 2.0
// (protocol/enthalpy_minimization.h); the cell's strain rate is capped by
// the compression rate. Frictionless packings are then polished by Newton's
// method on the exact stiffness matrix (protocol/newton_polish.h); should
// the matrix be indefinite, FIRE goes on to a tighter tolerance and Newton
// tries again. Frictional packings (tangential springs and Coulomb friction
// on from the gas) are relaxed by FIRE over translations and spins to the
// final tolerances.
//
// relaxer damped (the paper's dynamics), or protocol relax:
// Stage 1, quasi-static compression: starting from a random gas, the cell is
// compressed in increments (each applied at a constant strain rate, then
// relaxed at fixed cell). Below jamming the relaxation returns p and Z to
// zero (point A of Fig. 3a); above it p > 0. The increment follows the
// Hertz scaling p^(2/3) ~ (phi - phi_J) once two jammed points exist, and an
// increment that overshoots p_t by more than overshoot_factor is undone and
// retried smaller, so the packing reaches p_t from below.
// Stage 2:
//   servo:  d(eps)/dt = g (p - p_t) with the damped dynamics until the
//           verdict below holds;
//   relax:  relaxation at fixed cell without servo (p ends near, not at,
//           p_t; no pressure criterion), damped or FIRE (then Newton at
//           fixed cell where frictionless).
// Every path ends on the one verdict of measure/equilibrium.h: converged
// means at equilibrium with a rigid backbone, never merely "no force left".
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/equilibrium.h"
#include "io/checkpoint_sink.h"
#include "protocol/relaxation.h"

namespace granpack {

enum class PrepProtocol { Servo, Relax };

struct PreparationSettings {
  double target_pressure = 1e5;        // p_t [Pa] (2D: N/m)
  PrepProtocol protocol = PrepProtocol::Servo;
  Relaxer relaxer = Relaxer::Fire;
  CellFreedom cell = CellFreedom::Isotropic;  // fire + servo: which strains the cell may take
  double time_step = 0.0;              // dt [s]
  GlobalDamping damping;               // of the damped dynamics [1/s]
  double compression_rate = 0.0;       // strain rate of the compression increments; FIRE: cap on the cell's [1/s]
  double initial_increment = 5e-3;     // first compression increment (linear strain)
  double overshoot_factor = 2.0;       // an increment may overshoot p_t by this factor
  double stage_force_tolerance = 1e-3; // relaxation between increments, or until p settles...
  double settle_tolerance = 1e-2;      // ...within this fraction over four damping times
  double pressure_tolerance = 1e-3;    // final |p - p_t| / p_t (servo; relaxed cell: every stress component)
  double force_tolerance = 1e-5;       // final force ratio (and torque ratio)
  double backbone_floor = 0.5;         // final: non-rattler fraction at least this
  // fire + servo, frictionless: FIRE hands over to the Newton polish at these.
  double fire_force_tolerance = 1e-6, fire_stress_tolerance = 1e-4;
  bool newton_polish = true;           // fire, frictionless: polish with Newton
  double servo_closure_per_step = 2e-3;  // fraction of the pressure gap the servo closes per step
  std::uint64_t max_steps = 5000000;   // budget over all stages
};

struct TrajectoryPoint {
  std::uint64_t step;
  std::string stage;  // "compress", "relaxed", "servo", "fire", "newton", "final"
  double pressure, phi, Z, Z_nonrattler, unbalanced_force_ratio;
};

// What a preparation has counted so far (a checkpoint carries it).
struct PreparationCounters {
  std::uint64_t steps = 0;
  std::uint64_t compression_increments = 0, rejected_increments = 0;
  std::uint64_t newton_iterations = 0;
  std::uint64_t newton_solves = 0;  // linear solves of the polish, failed ones (a shift too small) included
  std::uint64_t fire_stalls = 0;  // FIRE stages handed on at a stall (protocol/enthalpy_minimization.h)
  double newton_factor_bytes = 0.0;  // the polish's largest Cholesky factor, as analysed (0: none)
  double round_off_floor = 0.0;  // Newton: the estimated floor of the force ratio (0: not polished)
  std::vector<TrajectoryPoint> trajectory;
};

struct PreparationResult : PreparationCounters {
  bool converged = false;
  std::string diagnosis;   // why it did not converge
  double pressure = 0.0, unbalanced_force_ratio = 0.0;
  std::string newton_solver;  // the polish's linear solve (response/shifted_solve.h); empty: no polish
  EquilibriumVerdict verdict;    // of the final state
};

using PreparationObserver = std::function<void(const TrajectoryPoint&)>;

// What a checkpoint of a preparation holds beside its live state.
struct PreparationResume {
  nlohmann::json progress;              // protocol/preparation_checkpoint.h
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
