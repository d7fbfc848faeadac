#include "workflow/prepare_job.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "workflow/option_names.h"
#include "dynamics/enthalpy_fire.h"
#include "measure/contacts.h"
#include "measure/force_distribution.h"
#include "measure/measures_json.h"
#include "measure/recorded_verdict.h"
#include "workflow/model_system.h"
#include "protocol/jamming_estimate.h"
#include "protocol/preparation_checkpoint.h"
#include "protocol/uniaxial_compression.h"
#include "workflow/wall_budget.h"

namespace granpack {

namespace {

// Densest packing fraction the compression can pass through (crystal).
double densest_phi(int dim) { return dim == 3 ? 0.74 : 0.91; }

// The cell's side ratios from --aspect (a cube without it).
Vec3 aspect_of(const PrepareRequest& o) {
  if (o.aspect.empty()) return Vec3::Ones();
  if (o.aspect.size() != static_cast<std::size_t>(o.dim))
    throw InputError(fmt::format("{}: {} side ratios given for a {}D cell (e.g. {})", option("aspect"), o.aspect.size(), o.dim,
                                 option_value("aspect", o.dim == 3 ? "8,1,1" : "8,1")));
  Vec3 a = Vec3::Ones();
  for (int k = 0; k < o.dim; ++k) {
    if (!(o.aspect[static_cast<std::size_t>(k)] > 0.0) || !std::isfinite(o.aspect[static_cast<std::size_t>(k)]))
      throw InputError(
          fmt::format("{}: side ratio {} must be a finite number > 0", option("aspect"), o.aspect[static_cast<std::size_t>(k)]));
    a[k] = o.aspect[static_cast<std::size_t>(k)];
  }
  return a;
}

// The request's own ranges, before anything is built; fills in the defaults.
void validate_request(PrepareRequest& o) {
  if (o.dim != 2 && o.dim != 3) throw InputError(fmt::format("{}: must be 2 or 3", option_value("dim", o.dim)));
  if (!o.p) o.p = default_pressure(o.dim);
  if (!(*o.p > 0.0))
    throw InputError(fmt::format("{}: the target pressure must be > 0 [Pa] (2D: [N/m])", option_value("p", *o.p)));
  if (o.N < 1) throw InputError(option_value("N", o.N) + ": need at least one grain");
  if (o.protocol != "servo" && o.protocol != "relax" && o.protocol != "uniaxial")
    throw InputError(fmt::format("{}: must be servo, relax or uniaxial", option_value("protocol", o.protocol)));
  if (o.friction != "on" && o.friction != "off")
    throw InputError(fmt::format("{}: must be on or off", option_value("friction", o.friction)));
  if (o.relaxer != "fire" && o.relaxer != "damped")
    throw InputError(fmt::format("{}: must be fire or damped", option_value("relaxer", o.relaxer)));
  if (o.cell != "isotropic" && o.cell != "relaxed")
    throw InputError(fmt::format("{}: must be isotropic or relaxed", option_value("cell", o.cell)));
  if (o.max_steps == 0) throw InputError(option_value("max-steps", 0) + ": the step budget must be at least one step");
  if (!(o.max_time >= 0.0) || !std::isfinite(o.max_time))
    throw InputError(fmt::format("{}: the wall-time budget must be a finite number of seconds >= 0 (0: none)",
                                 option_value("max-time", o.max_time)));
  if (o.protocol == "uniaxial" && o.cell != "isotropic")
    throw InputError(fmt::format("{}: the uniaxial protocol strains the last axis only", option_value("cell", o.cell)));
  if (o.protocol == "uniaxial" && o.relaxer == "fire") o.cell = "uniaxial";
  if (o.initial_phi == 0.0) o.initial_phi = o.dim == 3 ? 0.3 : 0.5;
  if (!(o.initial_phi > 0.0 && o.initial_phi <= (o.dim == 3 ? 0.35 : 0.55)))
    throw InputError(fmt::format("{}: must lie in (0, {}] (random sequential addition of the gas)",
                                 option_value("initial-phi", o.initial_phi), o.dim == 3 ? 0.35 : 0.55));
  const bool polished = o.relaxer == "fire" && o.friction == "off";
  if (o.pressure_tolerance == 0.0) o.pressure_tolerance = polished ? 1e-8 : 1e-3;
  if (o.force_tolerance == 0.0) o.force_tolerance = polished ? 1e-10 : 1e-5;
  if (!(o.pressure_tolerance > 0.0))
    throw InputError(fmt::format("{}: must be > 0", option_value("pressure-tolerance", o.pressure_tolerance)));
  if (!(o.force_tolerance > 0.0))
    throw InputError(fmt::format("{}: must be > 0", option_value("force-tolerance", o.force_tolerance)));
  if (!(o.fire_tolerance > 0.0))
    throw InputError(fmt::format("{}: must be > 0", option_value("fire-tolerance", o.fire_tolerance)));
  if (o.time_step < 0.0 || !std::isfinite(o.time_step))
    throw InputError(fmt::format("{}: must be > 0 [s] (or 0: the model's)", option_value("time-step", o.time_step)));
  if (o.compression_rate < 0.0 || !std::isfinite(o.compression_rate))
    throw InputError(
        fmt::format("{}: must be > 0 [1/s] (or 0: the default)", option_value("compression-rate", o.compression_rate)));
}

void check_feasible(const PrepareRequest& o, const System& gas, const PreparationSettings& s) {
  // The neighbour list needs a cell at least two cut-offs wide, along its
  // shortest side, at the densest state (uniaxial: only the last side
  // shrinks, by phi_gas / phi_densest).
  const Vec3 aspect = aspect_of(o);
  double product = 1.0;
  for (int k = 0; k < o.dim; ++k) product *= aspect[k];
  const double unit_side = std::pow(gas.particles().solid_volume(o.dim) / product, 1.0 / o.dim);
  auto side_at = [&](int k, double phi) { return aspect[k] * unit_side * std::pow(phi, -1.0 / o.dim); };
  double side = INFINITY;
  for (int k = 0; k < o.dim; ++k) {
    const double densest = o.protocol != "uniaxial" ? side_at(k, densest_phi(o.dim))
                           : k == o.dim - 1         ? side_at(k, o.initial_phi) * o.initial_phi / densest_phi(o.dim)
                                                    : side_at(k, o.initial_phi);
    side = std::min(side, densest);
  }
  const double cutoff = 2.0 * gas.particles().max_radius() + gas.neighbors().skin();
  if (side < 2.0 * cutoff) {
    const double needed = static_cast<double>(o.N) * std::pow(2.0 * cutoff / side, o.dim);
    throw InputError(
        fmt::format("{}: too few grains: the {}D cell would shrink to {:.3g} m, less than two neighbour "
                    "cut-offs ({:.3g} m); use at least {:.0f} grains",
                    option_value("N", o.N), o.dim, side, 2.0 * cutoff, std::ceil(needed)));
  }
  // Reaching jamming (phi about 0.64 in 3D, 0.84 in 2D) from the gas takes
  // at least this many steps (FIRE's steps grow to dt_max).
  const double strain = std::log((o.dim == 3 ? 0.64 : 0.84) / o.initial_phi) / o.dim;
  const double longest_step = s.relaxer == Relaxer::Fire ? EnthalpyFireSettings{}.dt_max_factor * s.time_step : s.time_step;
  const double minimum = strain / (s.compression_rate * longest_step);
  if (static_cast<double>(s.max_steps) < minimum)
    throw InputError(
        fmt::format("{}: impossible budget: compressing the gas to jamming at the compression "
                    "rate {:.4g} /s alone takes about {:.0f} steps",
                    option_value("max-steps", s.max_steps), s.compression_rate, minimum));
}

EquilibriumTolerances tolerances_of(const PreparationSettings& s) {
  return {s.pressure_tolerance, s.force_tolerance, s.force_tolerance, s.backbone_floor};
}

// --protocol uniaxial --relaxer damped (Fig. 11a): the gas compressed along
// the last axis only, in relaxed increments, until the relaxed axial stress
// reaches --p (within a factor 3), then balanced.
PreparationResult prepare_uniaxially(System& system, const PreparationSettings& s, const PrepareReport& report) {
  UniaxialSettings u;
  u.axis = system.dim() - 1;
  u.target_stress = s.target_pressure;
  u.strain_per_step = s.compression_rate * s.time_step;
  u.time_step = s.time_step;
  u.damping = s.damping;
  u.force_tolerance = s.force_tolerance;
  u.max_steps = s.max_steps;
  const UniaxialResult ur = compress_uniaxially(system, u, [&](std::uint64_t step, double axial, bool accepted) {
    if (report)
      report({{"step", step}, {"stage", "uniaxial"}, {"relaxed_axial_stress", axial}, {"accepted", accepted}},
             fmt::format("prepare: step {} [uniaxial] relaxed axial stress = {:.4g} (target {:.4g}){}", step, axial,
                         s.target_pressure, accepted ? "" : " undone"));
  });
  PreparationResult r;
  r.steps = ur.steps;
  r.unbalanced_force_ratio = ur.unbalanced_force_ratio;
  r.pressure = ur.stress.trace() / system.dim();
  if (!ur.converged) r.diagnosis = "uniaxial compression: " + ur.diagnosis;
  r.verdict = equilibrium_verdict(system, measure_packing(system), std::nullopt, tolerances_of(s));
  r.converged = ur.converged && r.verdict.at_equilibrium;
  if (ur.converged && !r.converged) r.diagnosis = "not at equilibrium: " + r.verdict.summary();
  r.compression_increments = ur.increments;
  r.rejected_increments = ur.rejected_increments;
  return r;
}

}  // namespace

double default_pressure(int dim) { return dim == 2 ? 20.0 : 1e5; }

double estimated_largest_overlap(const io::Model& model, int dim, double p) {
  const double R = model.radii(dim).mean_radius();
  return kLargestOverMeanOverlap * jammed_mean_overlap(model.law, R, p, dim) / R;
}

void require_within_model(const io::Model& model, int dim, double p, double max_overlap, const std::string& name) {
  const double largest = estimated_largest_overlap(model, dim, p);
  if (largest <= max_overlap) return;
  throw InputError(fmt::format(
      "{}: beyond the model: at this pressure the contacts would reach half overlaps of about {:.2g} of the smaller radius "
      "(docs/preparation.md \"Pressures\"), past the blow-up limit {:g} ({}) near which Hertz contacts stop holding{}",
      option_value(name, p), largest, max_overlap, option("max-overlap"),
      dim == 2 ? "; in 2D the pressure is a line pressure [N/m]: 3D's 10 kPa - 100 MPa correspond to 2 - 2e4 N/m" : ""));
}

PreparationPlan plan_preparation(PrepareRequest o, const io::Model& model, const BlowUpLimits& limits) {
  validate_request(o);
  require_within_model(model, o.dim, *o.p, limits.max_overlap_ratio, "p");
  const bool frictional = o.friction == "on";
  ContactLaw law = frictional ? model.law : ContactLaw::frictionless(model.material);
  if (frictional && !law.has_tangential()) law.tangential = TangentialLaw::Mindlin;
  const Vec3 aspect = aspect_of(o);
  PreparationPlan plan{o, PreparationSettings{}, make_gas_system(model, static_cast<std::size_t>(o.N), o.dim, o.initial_phi, o.seed, law, aspect), {}};
  PreparationSettings& s = plan.settings;
  s.target_pressure = *o.p;
  s.protocol = o.protocol == "relax" ? PrepProtocol::Relax : PrepProtocol::Servo;  // uniaxial + fire: a servo on sigma_zz
  s.relaxer = o.relaxer == "fire" ? Relaxer::Fire : Relaxer::Damped;
  s.time_step = o.time_step > 0.0 ? o.time_step : model_time_step(model, plan.system);
  s.compression_rate = o.compression_rate > 0.0 ? o.compression_rate : 1e-5 / s.time_step;
  // Global damping: the configured one, or 2e-3 per time step (about a tenth
  // of the contact frequency of a dense packing at 100 kPa).
  const double gamma = model.dynamics.damping > 0.0 ? model.dynamics.damping : 2e-3 / s.time_step;
  s.damping = {gamma, model.dynamics.rotational_damping > 0.0 ? model.dynamics.rotational_damping : gamma};
  s.pressure_tolerance = o.pressure_tolerance;
  s.force_tolerance = o.force_tolerance;
  s.fire_force_tolerance = o.fire_tolerance;
  s.cell = cell_freedom_from(o.cell);
  s.max_steps = o.max_steps;
  check_feasible(o, plan.system, s);
  plan.record.material = model.material;
  plan.record.time_step = s.time_step;
  plan.record.config = model.config.source_text();
  plan.record.protocol = protocol_record(o);
  return plan;
}

std::string protocol_record(const PrepareRequest& o, std::optional<bool> converged) {
  nlohmann::json j{{"name", "prepare"}, {"protocol", o.protocol}, {"friction", o.friction}, {"relaxer", o.relaxer},
                   {"cell", o.cell},    {"p_target", *o.p}, {"seed", o.seed}};
  if (converged) j["converged"] = *converged;
  return j.dump();
}

namespace {

// The result of a run its wall-time budget stopped: not converged, with the
// verdict on the last state.
PreparationResult stopped_preparation(const System& system, const io::RunRecord& record, const PreparationSettings& s,
                                      std::string diagnosis) {
  PreparationResult r;
  r.converged = false;
  r.diagnosis = std::move(diagnosis);
  r.steps = system.step;
  r.verdict = recorded_verdict(system, measure_packing(system), record, "the stopped run", tolerances_of(s));
  return r;
}

PreparationResult prepare(System& system, const PrepareRequest& request, const PreparationSettings& s, const PrepareReport& report,
                          CheckpointSink* sink, PreparationResume* resume) {
  // The damped uniaxial protocol has no checkpoints (yet); it does get the blow-up detection.
  if (request.protocol == "uniaxial" && request.relaxer == "damped") return prepare_uniaxially(system, s, report);
  return prepare_packing(
      system, s,
      [&](const TrajectoryPoint& t) {
        if (!report) return;
        report({{"step", t.step}, {"stage", t.stage}, {"p", t.pressure}, {"phi", t.phi}, {"Z", t.Z},
                {"Z_nonrattler", t.Z_nonrattler}, {"unbalanced_force_ratio", t.unbalanced_force_ratio}},
               fmt::format("prepare: step {} [{}] p = {:.4g} (target {:.4g}), phi = {:.4f}, Z_nr = {:.3f}, unbalanced {:.2e}", t.step,
                           t.stage, t.pressure, *request.p, t.phi, t.Z_nonrattler, t.unbalanced_force_ratio));
      },
      sink, resume);
}

}  // namespace

PreparationRun run_preparation(System& system, const PrepareRequest& request, const PreparationSettings& s,
                               const io::RunRecord& record, const BlowUpLimits& limits, const PrepareReport& report,
                               CheckpointSink* sink, PreparationResume* resume) {
  StepMonitor monitor(limits);
  const ScopedStepMonitor monitoring(monitor);
  BudgetSink budget{WallBudget(request.max_time)};
  try {
    return {prepare(system, request, s, report, sink ? sink : &budget, resume), false};
  } catch (const WallBudgetSpent& e) {
    return {stopped_preparation(system, record, s, e.what()), true};
  }
}

nlohmann::json preparation_summary(const System& system, const PrepareRequest& o, const PreparationSettings& s,
                                   const PreparationResult& r, double wall_s, bool resumed) {
  const auto contacts = contact_records(system);  // the forces of the last step: nothing is recomputed
  const PackingMeasures m = measure_packing(system, contacts);
  const ForceDistribution fd = normal_force_distribution(contacts);
  nlohmann::json summary = measures_json(system, m);
  // The stress --p sets: p, or sigma_zz (2D: sigma_yy) in a uniaxial cell.
  const bool uniaxial = o.protocol == "uniaxial";
  const double controlled = uniaxial ? m.stress(system.dim() - 1, system.dim() - 1) : m.pressure;
  summary.update({{"p_target", *o.p},
                  {"stress_controlled", uniaxial ? (system.dim() == 3 ? "sigma_zz" : "sigma_yy") : "p"},
                  {"stress_controlled_value", controlled},
                  {"pressure_deviation", std::abs(controlled - *o.p) / *o.p},
                  {"pressure_tolerance", o.pressure_tolerance},
                  {"force_tolerance", o.force_tolerance},
                  {"converged", r.converged},
                  {"equilibrium", equilibrium_json(r.verdict)},
                  {"diagnosis", r.diagnosis},
                  {"newton_iterations", r.newton_iterations},
                  {"newton_solves", r.newton_solves},
                  {"fire_stalls", r.fire_stalls},
                  {"newton_solver", r.newton_solver},
                  {"newton_factor_bytes", r.newton_factor_bytes},
                  {"round_off_floor", r.round_off_floor},
                  {"cell", o.cell},
                  {"steps", r.steps},
                  {"wall_s", wall_s},
                  {"time_step_s", s.time_step},
                  {"resumed", resumed},
                  {"damping_per_s", s.damping.translational},
                  {"compression_rate_per_s", s.compression_rate},
                  {"compression_increments", r.compression_increments},
                  {"rejected_increments", r.rejected_increments},
                  {"protocol", o.protocol},
                  {"friction", o.friction == "on"},
                  {"relaxer", o.relaxer},
                  {"seed", o.seed},
                  {"force_distribution", {{"bin_width", fd.bin_width}, {"mean_force", fd.mean_force}, {"density", fd.density},
                                          {"overflow", fd.overflow}}}});
  return summary;
}

}  // namespace granpack
