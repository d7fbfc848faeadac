// The state of a strain-step moduli run (protocol/strain_step_moduli.h) between
// two of its steps, as it goes into a checkpoint (io/checkpoint_sink.h):
// the settling, the finished strain steps (each with its trace), and the
// relaxation of the step under way.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "protocol/strain_step.h"

namespace granpack {

struct ModuliProgress {
  // settle: settling the moduli state (the live state); steps: the strain
  // steps (the live state is the settled one, or, inside a step's
  // relaxation, the step's own, with the settled one as extra "reference").
  std::string phase = "settle";
  double settle_tolerance = 0.0;
  bool settled = false;
  std::uint64_t settle_steps = 0;
  Mat3 reference_stress = Mat3::Zero();
  std::vector<StrainStepResult> results;  // finished steps: amplitude, test, +d then -d
  bool in_relaxation = false;
  StrainStepResult partial;  // of the step under way
  RelaxationPoint point;     // of the settling or of the step under way
};

nlohmann::json moduli_progress_json(const ModuliProgress& p);
ModuliProgress moduli_progress_from(const nlohmann::json& j);

}  // namespace granpack
