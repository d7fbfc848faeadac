// The state of a strain-step moduli run (protocol/strain_step_moduli.h)
// between two of its steps, as it goes into a checkpoint
// (io/checkpoint_sink.h, protocol/checkpoint_json.h): the settling, the
// finished strain steps (each with its trace), and the relaxation of the
// step under way.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "protocol/checkpoint_json.h"
#include "protocol/strain_step.h"

namespace granpack {

// Where the run stands between two relaxations.
struct ModuliStage {
  // settle: settling the moduli state (the live state); steps: the strain
  // steps (the live state is the settled one, or, inside a step's
  // relaxation, the step's own, with the settled one as extra "reference").
  std::string phase = "settle";
  double settle_tolerance = 0.0;
  bool settled = false;
  std::uint64_t settle_steps = 0;
  Mat3 reference_stress = Mat3::Zero();
  std::vector<StrainStepResult> results;  // finished steps: amplitude, test, +d then -d
  bool in_relaxation = false;             // `partial` and `point` are under way
};

struct ModuliProgress : ModuliStage {
  StrainStepResult partial;  // of the step under way
  RelaxationPoint point;     // of the settling or of the step under way
};

// Checkpoints store a trace sample as [step, time, stress].
void to_json(nlohmann::json& j, const StressSample& s);
void from_json(const nlohmann::json& j, StressSample& s);

// With defaults: checkpoints written before the mobilised counts read as 0.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(StrainStepResult, strain, stress_before, stress_affine, stress_relaxed, trace,
                                                converged, steps, unbalanced_after_step, unbalanced_final, torque_after_step,
                                                torque_final, tolerance, mobilised_before, mobilised_after)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RelaxationPoint, steps, next_sample, last_stress, window_start, window_stress,
                                   stress_settled)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ModuliStage, phase, settle_tolerance, settled, settle_steps, reference_stress, results,
                                   in_relaxation)

// The stage, and the step under way while one is.
void to_json(nlohmann::json& j, const ModuliProgress& p);
void from_json(const nlohmann::json& j, ModuliProgress& p);

}  // namespace granpack
