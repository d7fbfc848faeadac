// The state of a preparation between two of its steps (protocol/
// preparation.h), as it goes into a checkpoint (io/checkpoint_sink.h,
// protocol/checkpoint_json.h): the stage, the loop variables of the
// compression and of the servo, the FIRE or damped relaxation under way,
// and the result so far (counters and the trajectory, which the resumed run
// replays to its observer); and the settings the run was started with.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "protocol/checkpoint_json.h"
#include "protocol/preparation.h"

namespace granpack {

// The loop variables of a preparation (what a checkpoint holds beside the counters).
struct PreparationLoop {
  // Where a resumed run re-enters:
  //   compress      the top of a compression increment (the live state is the accepted one)
  //   trial         the relaxation of a trial increment (extra state "accepted")
  //   damped_servo  the top of a servo step with step % check == 0
  //   enthalpy_fire a check of FIRE stage `fire_stage` of the enthalpy
  //                 minimisation (`fire`, once `fire_started`; else its start)
  //   newton        the top of a Newton iteration of the polish (`polish`;
  //                 extra state "within_floor" where the polish holds one)
  //   polish_fire   a check of a FIRE fallback of the polish (`polish`, `fire`)
  //   relax         the final relaxation at fixed cell (protocol relax)
  std::string stage = "compress";
  double increment = 0.0, strain = 0.0, unjammed_strain = 0.0;  // compression (linear strain)
  std::vector<std::pair<double, double>> jammed;                 // (strain, relaxed p) of accepted jammed states
  double bulk_stiffness = 0.0;                                   // dp/d(eps_vol) [Pa]
  std::uint64_t servo_step = 0;                                  // damped servo
  ForceSummary servo_forces;
  EnthalpyFireState fire;                                        // enthalpy minimisation
  ForceSummary fire_forces;
  FireStall fire_stall;
  PolishProgress polish;                                         // the Newton polish (stages newton, polish_fire)
  bool fire_started = false;
  std::size_t fire_stage = 0;                                    // index into the FIRE stage pressures
  bool in_relaxation = false;                                    // `relaxation` is under way
};

struct PreparationProgress : PreparationLoop {
  PreparationResult result;  // its counters go into the checkpoint
  RelaxProgress relaxation;
};

// Checkpoints store a trajectory point as [step, stage, p, phi, Z, Z_nonrattler, force ratio].
void to_json(nlohmann::json& j, const TrajectoryPoint& t);
void from_json(const nlohmann::json& j, TrajectoryPoint& t);

// WITH_DEFAULT: checkpoints written before the FIRE stall test (0.1.0) lack its fields.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PreparationCounters, steps, compression_increments, rejected_increments,
                                                newton_iterations, newton_solves, fire_stalls, newton_factor_bytes,
                                                round_off_floor,
                                                trajectory)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PreparationLoop, stage, increment, strain, unjammed_strain, jammed,
                                                bulk_stiffness, servo_step, servo_forces, fire, fire_forces, fire_stall,
                                                polish, fire_started, fire_stage, in_relaxation)

// The loop and the counters side by side, and the relaxation while one is under way.
void to_json(nlohmann::json& j, const PreparationProgress& p);
void from_json(const nlohmann::json& j, PreparationProgress& p);

NLOHMANN_JSON_SERIALIZE_ENUM(PrepProtocol, {{PrepProtocol::Servo, "servo"}, {PrepProtocol::Relax, "relax"}})
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PreparationSettings, target_pressure, protocol, relaxer, cell, time_step, damping,
                                   compression_rate, initial_increment, overshoot_factor, stage_force_tolerance,
                                   settle_tolerance, pressure_tolerance, force_tolerance, backbone_floor,
                                   fire_force_tolerance, fire_stress_tolerance, newton_polish, servo_closure_per_step,
                                   max_steps)

}  // namespace granpack
