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
#include "dynamics/step_monitor.h"
#include "io/json_values.h"
#include "io/state_file.h"
#include "protocol/preparation_checkpoint.h"

namespace granpack {

// What a preparation is asked for. Zeros (and an unset p) mean "the
// default", filled in by plan_preparation. Names as on the command line (`granpack prepare --help`).
struct PrepareRequest {
  long long N = 10000;  // signed, so that a negative count is refused, not wrapped
  int dim = 3;
  std::optional<double> p;  // p_t [Pa] (2D: N/m); uniaxial: sigma_zz (2D: sigma_yy); unset: default_pressure(dim)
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

// The dimension's default target pressure: the paper's reference 100 kPa;
// in 2D 20 N/m, 100 kPa times the mean diameter of the default grains
// (0.2 mm). The pressures granpack prepares at are the paper's 10 kPa to
// 100 MPa, in 2D the same times that diameter: 2 to 2e4 N/m
// (docs/preparation.md "Pressures").
double default_pressure(int dim);

// The largest half overlap, over the smaller radius, that a packing of the
// model's grains reaches at pressure p: the mean-field estimate of the mean
// overlap (protocol/jamming_estimate.h) times kLargestOverMeanOverlap.
inline constexpr double kLargestOverMeanOverlap = 3.0;
double estimated_largest_overlap(const io::Model& model, int dim, double p);

// Refuses (InputError naming the option `name` and the overlap the pressure would
// reach) a pressure beyond the model: one whose estimated largest overlap
// exceeds max_overlap, the blow-up limit (dynamics/step_monitor.h), near
// which Hertz contacts stop holding.
void require_within_model(const io::Model& model, int dim, double p, double max_overlap, const std::string& name);

// The run a request implies: its gas, settings and record.
struct PreparationPlan {
  PrepareRequest request;  // with the defaults filled in
  PreparationSettings settings;
  System system;           // the random gas
  io::RunRecord record;    // material, time step, configuration and protocol
};

// Validates the request against the model (InputError naming the option:
// p <= 0 or beyond the model at the blow-up limits, too few grains for the
// cell, an aspect ratio <= 0, a budget too small to reach jamming, ...) and
// builds the gas. `model.config` must be finished by the caller.
PreparationPlan plan_preparation(PrepareRequest request, const io::Model& model, const BlowUpLimits& limits);

// Called as the run goes: a log record (step, stage, p, phi, Z, ...) and a
// one-line status for people.
using PrepareReport = std::function<void(const nlohmann::json& record, const std::string& line)>;

// How a run ended: its result, and whether its wall-time budget stopped it.
struct PreparationRun {
  PreparationResult result;
  bool budget_spent = false;  // stopped at a safe point: not converged, the last state kept
};

// Runs `system` (the plan's gas, or a checkpoint's live state with
// `resume`) to the request's equilibrium, the way both front ends run it:
// under the blow-up detection with `limits` (dynamics/step_monitor.h: a
// BlowUpError says what failed), checkpoints offered to `sink`, which also
// keeps the wall-time budget (--max-time); without a sink the budget is kept
// by a BudgetSink (workflow/wall_budget.h). A spent budget ends the run with
// the last state, not converged.
PreparationRun run_preparation(System& system, const PrepareRequest& request, const PreparationSettings& settings,
                               const io::RunRecord& record, const BlowUpLimits& limits, const PrepareReport& report,
                               CheckpointSink* sink = nullptr, PreparationResume* resume = nullptr);

// The record's protocol field (JSON text), with the verdict once known.
std::string protocol_record(const PrepareRequest& request, std::optional<bool> converged = std::nullopt);

// summary.json of a finished (or stopped) preparation of `system`: its
// measures, the verdict and the run's fields.
nlohmann::json preparation_summary(const System& system, const PrepareRequest& request, const PreparationSettings& settings,
                                   const PreparationResult& result, double wall_s, bool resumed);

}  // namespace granpack
