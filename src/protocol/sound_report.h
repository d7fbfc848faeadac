// A pulse experiment (protocol/sound_experiment.h) as `granpack sound`
// reports it and granpack.sound returns it (docs/sound.md): the summary's
// fields, each pulse's speeds beside the packing's linear response.
#pragma once

#include <nlohmann/json.hpp>

#include "measure/packing_measures.h"
#include "protocol/sound_experiment.h"

namespace granpack {

// One pulse: arrivals, speeds, the linearity check, dispersion.
nlohmann::json pulse_json(const PulseMeasurement& m, const SoundExperiment& e);

// The whole experiment (without the input's name and verdict).
nlohmann::json sound_json(const SoundExperiment& e, const SoundSettings& s, const System& packing, const PackingMeasures& measures);

}  // namespace granpack
