// A whole preparation, from the request to its summary, as `granpack
// prepare` runs it and granpack.prepare returns it (docs/preparation.md):
// the request validated once, the gas and the settings it implies, the run
// (protocol/preparation.h; the damped uniaxial compression of Fig. 11a by
// protocol/uniaxial_compression.h), and the summary's fields. The command
// line adds the files, the checkpoints and the printing; Python the arrays.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/model_config.h"
#include "io/state_file.h"
#include "protocol/preparation_checkpoint.h"

namespace granpack {

// What a preparation is asked for. Zeros mean "the default", filled in by
// plan_preparation. Names as on the command line (`granpack prepare --help`).
struct PrepareRequest {
  std::size_t N = 10000;
  int dim = 3;
  double p = 1e5;  // p_t [Pa] (2D: N/m); uniaxial: sigma_zz (2D: sigma_yy)
  std::string protocol = "servo";  // servo | relax | uniaxial
  std::string friction = "off";    // on: tangential springs and Coulomb friction from the gas
  std::string relaxer = "fire";    // fire | damped
  std::string cell = "isotropic";  // isotropic | relaxed (uniaxial + fire: set to "uniaxial")
  std::uint64_t seed = 1;
  double initial_phi = 0.0;        // 0: 0.3 in 3D, 0.5 in 2D
  std::vector<double> aspect;      // side ratios of the cell (empty: a cube)
  double compression_rate = 0.0;   // [1/s]; 0: 1e-5 per time step
  // 0: the path's default (fire, frictionless: 1e-8 and 1e-10, the Newton
  // polish's; otherwise 1e-3 and 1e-5).
  double pressure_tolerance = 0.0, force_tolerance = 0.0;
  double fire_tolerance = 1e-6;    // fire, frictionless: FIRE hands over to Newton at this force ratio
  std::uint64_t max_steps = 20000000;
  double max_time = 0.0;           // wall-time budget [s] (0: none); kept by the caller's checkpoint sink
  double time_step = 0.0;          // [s]; 0: the model's (Appendix D)
};

// As a checkpoint stores it (the keys are the members' names).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PrepareRequest, N, dim, p, protocol, friction, relaxer, cell, seed, initial_phi, aspect,
                                   compression_rate, pressure_tolerance, force_tolerance, fire_tolerance, max_steps,
                                   max_time, time_step)

// The run a request implies: its gas, settings and record.
struct PreparationPlan {
  PrepareRequest request;  // with the defaults filled in
  PreparationSettings settings;
  System system;           // the random gas
  io::RunRecord record;    // material, time step, configuration and protocol
};

// Validates the request against the model (InputError naming the option:
// p <= 0, too few grains for the cell, an aspect ratio <= 0, a budget too
// small to reach jamming, ...) and builds the gas. `model.config` must be
// finished by the caller.
PreparationPlan plan_preparation(PrepareRequest request, const io::Model& model);

// Called as the run goes: a log record (step, stage, p, phi, Z, ...) and a
// one-line status for people.
using PrepareReport = std::function<void(const nlohmann::json& record, const std::string& line)>;

// Runs `system` (the plan's gas, or a checkpoint's live state with
// `resume`) to the request's equilibrium; checkpoints offered to `sink`.
PreparationResult run_preparation(System& system, const PrepareRequest& request, const PreparationSettings& settings,
                                  const PrepareReport& report, CheckpointSink* sink = nullptr,
                                  PreparationResume* resume = nullptr);

// The result of a run its wall-time budget stopped: not converged, with the
// verdict on the last state.
PreparationResult stopped_preparation(const System& system, const io::RunRecord& record, const PreparationSettings& settings,
                                      std::string diagnosis);

// The record's protocol field (JSON text), with the verdict once known.
std::string protocol_record(const PrepareRequest& request, std::optional<bool> converged = std::nullopt);

// summary.json of a finished (or stopped) preparation of `system`: its
// measures, the verdict and the run's fields.
nlohmann::json preparation_summary(const System& system, const PrepareRequest& request, const PreparationSettings& settings,
                                   const PreparationResult& result, double wall_s, bool resumed);

}  // namespace granpack
