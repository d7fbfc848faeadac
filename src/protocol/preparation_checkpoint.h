// The state of a preparation between two of its steps (protocol/
// preparation.h), as it goes into a checkpoint (io/checkpoint_sink.h):
// the stage, the loop variables of the compression and of the servo, the
// FIRE or damped relaxation under way, and the result so far (counters and
// the trajectory, which the resumed run replays to its observer).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "protocol/preparation.h"

namespace granpack {

struct PreparationProgress {
  // Where a resumed run re-enters:
  //   compress      the top of a compression increment (the live state is the accepted one)
  //   trial         the relaxation of a trial increment (extra state "accepted")
  //   damped_servo  the top of a servo step with step % check == 0
  //   enthalpy_fire a check of FIRE stage `fire_stage` of the enthalpy
//                 minimisation (`fire`, once `fire_started`; else its start)
  //   relax         the final relaxation at fixed cell (protocol relax)
  std::string stage = "compress";
  PreparationResult result;
  double increment = 0.0, strain = 0.0, unjammed_strain = 0.0;  // compression (linear strain)
  std::vector<std::pair<double, double>> jammed;                 // (strain, relaxed p) of accepted jammed states
  double bulk_stiffness = 0.0;                                   // dp/d(eps_vol) [Pa]
  std::uint64_t servo_step = 0;                                  // damped servo
  ForceSummary servo_forces;
  EnthalpyFireState fire;                                        // enthalpy minimisation
  ForceSummary fire_forces;
  bool fire_started = false;
  std::size_t fire_stage = 0;                                    // index into the FIRE stage pressures
  bool in_relaxation = false;
  RelaxProgress relaxation;
};

nlohmann::json progress_json(const PreparationProgress& p);
PreparationProgress preparation_progress_from(const nlohmann::json& j);

nlohmann::json settings_json(const PreparationSettings& s);
PreparationSettings preparation_settings_from(const nlohmann::json& j);

}  // namespace granpack
