// granpack prepare: a random gas -> a jammed packing at the target pressure
// (docs/preparation.md, protocol/preparation.h). Writes packing.h5 (also when it fails:
// the last state, for inspection or a longer run), summary.json,
// trajectory.csv (p, phi, Z vs step: the compression path of Fig. 3a)
// and log.jsonl. Exits 1 with a diagnosis when equilibrium is not reached.
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "cli/commands.h"
#include "cli/equilibrium_options.h"
#include "cli/checkpointer.h"
#include "measure/measures_json.h"
#include "cli/model_options.h"
#include "cli/run_output.h"
#include "cli/signals.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "io/state_file.h"
#include "measure/force_distribution.h"
#include "protocol/preparation.h"
#include "protocol/preparation_progress.h"
#include "protocol/uniaxial_compression.h"

namespace granpack::cli {

namespace {

struct PrepareOptions {
  std::string out;
  std::size_t n = 10000;
  int dim = 3;
  double pressure = 1e5;
  std::string protocol = "servo", friction = "off", relaxer = "fire", cell = "isotropic";  // cell "uniaxial": set by the protocol
  std::uint64_t seed = 1;
  double initial_phi = 0.0;  // 0: 0.3 in 3D, 0.5 in 2D
  std::vector<double> aspect;  // side ratios of the cell (empty: a cube)
  double compression_rate = 0.0;  // 0: 1e-5 per time step
  // 0: the path's default (fire, frictionless: 1e-8 and 1e-10, the Newton
  // polish's; otherwise 1e-3 and 1e-5).
  double pressure_tolerance = 0.0, force_tolerance = 0.0;
  double fire_tolerance = 1e-6;  // fire, frictionless: FIRE hands over to Newton at this force ratio
  std::uint64_t max_steps = 20000000;
  double max_time = 0.0;  // wall-time budget [s] (0: none)
  double time_step = 0.0;  // 0: the model's (Appendix D)
  ModelOptions model;
  RobustnessOptions robustness;
};

// What a checkpoint must hold to finish the run as it was started.
nlohmann::json options_json(const PrepareOptions& o, const PreparationSettings& s, double gamma) {
  return {{"out", o.out}, {"N", o.n}, {"dim", o.dim}, {"p", o.pressure}, {"protocol", o.protocol}, {"friction", o.friction},
          {"relaxer", o.relaxer}, {"cell", o.cell}, {"aspect", o.aspect}, {"seed", o.seed}, {"pressure_tolerance", o.pressure_tolerance},
          {"force_tolerance", o.force_tolerance}, {"max_time", o.max_time}, {"damping", gamma}, {"settings", settings_json(s)},
          {"robustness", o.robustness.to_json()}};
}

PrepareOptions options_from(const nlohmann::json& j, const std::string& dir) {
  PrepareOptions o;
  o.out = dir;
  o.n = j.at("N");
  o.dim = j.at("dim");
  o.pressure = j.at("p");
  o.protocol = j.at("protocol");
  o.friction = j.at("friction");
  o.relaxer = j.at("relaxer");
  o.cell = j.at("cell");
  o.aspect = j.at("aspect").get<std::vector<double>>();
  o.seed = j.at("seed");
  o.pressure_tolerance = j.at("pressure_tolerance");
  o.force_tolerance = j.at("force_tolerance");
  o.max_time = j.at("max_time");
  o.robustness.from_json(j.at("robustness"));
  return o;
}

// Densest packing fraction the compression can pass through (crystal).
double densest_phi(int dim) { return dim == 3 ? 0.74 : 0.91; }

// The cell's side ratios from --aspect (a cube without it).
Vec3 aspect_of(const PrepareOptions& o) {
  if (o.aspect.empty()) return Vec3::Ones();
  if (o.aspect.size() != static_cast<std::size_t>(o.dim))
    throw InputError(fmt::format("--aspect: {} side ratios given for a {}D cell (e.g. --aspect 8,1{})", o.aspect.size(), o.dim,
                                 o.dim == 3 ? ",1" : ""));
  Vec3 a = Vec3::Ones();
  for (int k = 0; k < o.dim; ++k) {
    if (!(o.aspect[static_cast<std::size_t>(k)] > 0.0) || !std::isfinite(o.aspect[static_cast<std::size_t>(k)]))
      throw InputError(fmt::format("--aspect: side ratio {} must be a finite number > 0", o.aspect[static_cast<std::size_t>(k)]));
    a[k] = o.aspect[static_cast<std::size_t>(k)];
  }
  return a;
}

void check_feasible(const PrepareOptions& o, const System& gas, const PreparationSettings& s) {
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
    const double needed = static_cast<double>(o.n) * std::pow(2.0 * cutoff / side, o.dim);
    throw InputError(fmt::format("--N {}: too few grains: the {}D cell would shrink to {:.3g} m, less than two neighbour "
                                 "cut-offs ({:.3g} m); use at least {:.0f} grains",
                                 o.n, o.dim, side, 2.0 * cutoff, std::ceil(needed)));
  }
  // Reaching jamming (phi about 0.64 in 3D, 0.84 in 2D) from the gas takes
  // at least this many steps (FIRE's steps grow to dt_max).
  const double strain = std::log((o.dim == 3 ? 0.64 : 0.84) / o.initial_phi) / o.dim;
  const double longest_step = s.relaxer == Relaxer::Fire ? EnthalpyFireSettings{}.dt_max_factor * s.time_step : s.time_step;
  const double minimum = strain / (s.compression_rate * longest_step);
  if (static_cast<double>(s.max_steps) < minimum)
    throw InputError(fmt::format("--max-steps {}: impossible budget: compressing the gas to jamming at the compression "
                                 "rate {:.4g} /s alone takes about {:.0f} steps",
                                 s.max_steps, s.compression_rate, minimum));
}

std::string trajectory_csv(const std::vector<TrajectoryPoint>& points) {
  std::string out = "step,stage,p,phi,Z,Z_nonrattler,unbalanced_force_ratio\n";
  for (const auto& t : points)
    out += fmt::format("{},{},{:.10g},{:.10g},{:.6g},{:.6g},{:.6g}\n", t.step, t.stage, t.pressure, t.phi, t.Z, t.Z_nonrattler,
                       t.unbalanced_force_ratio);
  return out;
}

// --protocol uniaxial (Fig. 11a): the gas compressed along the last
// axis only, in relaxed increments, until the relaxed axial stress reaches
// --p (within a factor 3), then balanced (protocol/uniaxial_compression.h).
PreparationResult prepare_uniaxially(System& system, const PreparationSettings& s, RunOutput& out) {
  UniaxialSettings u;
  u.axis = system.dim() - 1;
  u.target_stress = s.target_pressure;
  u.strain_per_step = s.compression_rate * s.time_step;
  u.time_step = s.time_step;
  u.damping = s.damping;
  u.force_tolerance = s.force_tolerance;
  u.max_steps = s.max_steps;
  const UniaxialResult ur = compress_uniaxially(system, u, [&](std::uint64_t step, double axial, bool accepted) {
    out.log({{"step", step}, {"stage", "uniaxial"}, {"relaxed_axial_stress", axial}, {"accepted", accepted}});
    out.progress(fmt::format("prepare: step {} [uniaxial] relaxed axial stress = {:.4g} (target {:.4g}){}", step, axial,
                             s.target_pressure, accepted ? "" : " undone"));
  });
  PreparationResult r;
  r.converged = ur.converged;
  r.steps = ur.steps;
  r.unbalanced_force_ratio = ur.unbalanced_force_ratio;
  r.pressure = ur.stress.trace() / system.dim();
  if (!ur.converged) r.diagnosis = "uniaxial compression: " + ur.diagnosis;
  r.verdict = equilibrium_verdict(system, measure_packing(system), std::nullopt,
                                  {s.pressure_tolerance, s.force_tolerance, s.force_tolerance, s.backbone_floor});
  r.converged = ur.converged && r.verdict.at_equilibrium;
  if (ur.converged && !r.converged) r.diagnosis = "not at equilibrium: " + r.verdict.summary();
  r.compression_increments = ur.increments;
  r.rejected_increments = ur.rejected_increments;
  return r;
}

void finish_prepare(const PrepareOptions& o, const PreparationSettings& s, double gamma, io::RunRecord record, System& system,
                    PreparationResume* resume, std::uint64_t generation);

void run_prepare(PrepareOptions o) {
  if (!(o.pressure > 0.0)) throw InputError(fmt::format("--p {}: the target pressure must be > 0 [Pa] (2D: [N/m])", o.pressure));
  if (o.n == 0) throw InputError("--N 0: need at least one grain");
  if (o.max_steps == 0) throw InputError("--max-steps 0: the step budget must be at least one step");
  if (!(o.max_time >= 0.0) || !std::isfinite(o.max_time))
    throw InputError(fmt::format("--max-time {}: the wall-time budget must be a finite number of seconds >= 0 (0: none)", o.max_time));
  if (o.protocol == "uniaxial" && o.cell != "isotropic")
    throw InputError(fmt::format("--cell {}: the uniaxial protocol strains the last axis only", o.cell));
  if (o.protocol == "uniaxial" && o.relaxer == "fire") o.cell = "uniaxial";
  if (o.initial_phi == 0.0) o.initial_phi = o.dim == 3 ? 0.3 : 0.5;
  if (!(o.initial_phi > 0.0 && o.initial_phi <= (o.dim == 3 ? 0.35 : 0.55)))
    throw InputError(fmt::format("--initial-phi {}: must lie in (0, {}] (random sequential addition of the gas)", o.initial_phi,
                                 o.dim == 3 ? 0.35 : 0.55));
  const bool polished = o.relaxer == "fire" && o.friction == "off";
  if (o.pressure_tolerance == 0.0) o.pressure_tolerance = polished ? 1e-8 : 1e-3;
  if (o.force_tolerance == 0.0) o.force_tolerance = polished ? 1e-10 : 1e-5;
  if (!(o.pressure_tolerance > 0.0)) throw InputError(fmt::format("--pressure-tolerance {}: must be > 0", o.pressure_tolerance));
  if (!(o.force_tolerance > 0.0)) throw InputError(fmt::format("--force-tolerance {}: must be > 0", o.force_tolerance));
  if (!(o.fire_tolerance > 0.0)) throw InputError(fmt::format("--fire-tolerance {}: must be > 0", o.fire_tolerance));
  Model model = build_model(o.model);
  model.config.finish();
  const bool frictional = o.friction == "on";
  ContactLaw law = frictional ? model.law : ContactLaw::frictionless(model.material);
  if (frictional && !law.has_tangential()) law.tangential = TangentialLaw::Mindlin;

  System system = make_gas_system(model, o.n, o.dim, o.initial_phi, o.seed, law, aspect_of(o));
  PreparationSettings s;
  s.target_pressure = o.pressure;
  s.protocol = o.protocol == "relax" ? PrepProtocol::Relax : PrepProtocol::Servo;  // uniaxial + fire: a servo on sigma_zz
  s.relaxer = o.relaxer == "fire" ? Relaxer::Fire : Relaxer::Damped;
  if (o.time_step < 0.0 || !std::isfinite(o.time_step))
    throw InputError(fmt::format("--time-step {}: must be > 0 [s] (or 0: the model's)", o.time_step));
  s.time_step = o.time_step > 0.0 ? o.time_step : model_time_step(model, system);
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
  check_feasible(o, system, s);
  parse_cadence(o.robustness.checkpoint_every);
  StepMonitor(o.robustness.limits());  // validates --max-overlap before anything is written

  io::RunRecord record;
  record.material = model.material;
  record.time_step = s.time_step;
  record.config = model.config.source_text();
  finish_prepare(o, s, gamma, std::move(record), system, nullptr, 0);
}

void resume_prepare(const std::string& dir) {
  ResumedRun run = read_resumable(dir, "prepare");
  const PrepareOptions o = options_from(run.options, dir);
  const PreparationSettings s = preparation_settings_from(run.options.at("settings"));
  io::RunRecord record = run.checkpoint.state.record;
  PreparationResume resume{std::move(run.progress), std::move(run.checkpoint.extras)};
  finish_prepare(o, s, run.options.at("damping"), std::move(record), run.checkpoint.state.system, &resume,
                 run.checkpoint.generation);
}

// Runs (or continues) the preparation with checkpoints and blow-up
// detection, then writes the outputs.
void finish_prepare(const PrepareOptions& o, const PreparationSettings& s, double gamma, io::RunRecord record, System& system,
                    PreparationResume* resume, std::uint64_t generation) {
  RunOutput out(o.out, "prepare");
  StepMonitor monitor(o.robustness.limits());
  const ScopedStepMonitor monitoring(monitor);
  const StopSignals signals;
  record.protocol = nlohmann::json{{"name", "prepare"}, {"protocol", o.protocol}, {"friction", o.friction},
                                   {"relaxer", o.relaxer}, {"cell", o.cell}, {"p_target", o.pressure}, {"seed", o.seed}}
                        .dump();
  RunCheckpointer checkpoints(o.out, "prepare", parse_cadence(o.robustness.checkpoint_every), record, options_json(o, s, gamma),
                              &monitor);
  if (resume) {
    checkpoints.resumed_at(system, generation);
    std::filesystem::remove(out.dir() / "log.jsonl");  // the resumed run replays its trajectory into it
  }
  checkpoints.set_wall_budget(o.max_time);
  const auto t0 = std::chrono::steady_clock::now();
  PreparationResult r;
  bool budget_spent = false;
  try {
    // The damped uniaxial protocol has no checkpoints (yet); it does get the blow-up detection.
    r = o.protocol == "uniaxial" && o.relaxer == "damped" ? prepare_uniaxially(system, s, out) : prepare_packing(
        system, s,
        [&](const TrajectoryPoint& t) {
          out.log({{"step", t.step}, {"stage", t.stage}, {"p", t.pressure}, {"phi", t.phi}, {"Z", t.Z},
                   {"Z_nonrattler", t.Z_nonrattler}, {"unbalanced_force_ratio", t.unbalanced_force_ratio}});
          out.progress(fmt::format("prepare: step {} [{}] p = {:.4g} (target {:.4g}), phi = {:.4f}, Z = {:.3f}, unbalanced {:.2e}",
                                   t.step, t.stage, t.pressure, o.pressure, t.phi, t.Z_nonrattler, t.unbalanced_force_ratio));
        },
        &checkpoints, resume);
  } catch (const RunInterrupted& e) {
    out.end_progress();
    fmt::print("{}\n", e.what());
    return;
  } catch (const WallBudgetSpent& e) {  // the outputs of the last state follow; the checkpoint stays
    out.end_progress();
    r.converged = false;
    r.diagnosis = e.what();
    r.steps = system.step;
    r.verdict = recorded_verdict(system, measure_packing(system), record, o.out,
                                 {s.pressure_tolerance, s.force_tolerance, s.force_tolerance, s.backbone_floor});
    budget_spent = true;
  } catch (const BlowUpError& e) {
    out.end_progress();
    throw BlowUpError(fmt::format("{}. The last good checkpoint is kept: {} (start again with a smaller --time-step, or inspect "
                                  "it)",
                                  e.what(), checkpoints.store().state_path().string()));
  }
  out.end_progress();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json protocol = nlohmann::json::parse(record.protocol);
  protocol["converged"] = r.converged;
  record.protocol = protocol.dump();
  io::write_state_file(out.file("packing.h5"), system, record);
  io::write_text_atomically(out.file("trajectory.csv"), trajectory_csv(r.trajectory));

  const auto contacts = contact_records(system);  // the forces of the last step: nothing is recomputed
  const PackingMeasures m = measure_packing(system, contacts);
  const ForceDistribution fd = normal_force_distribution(contacts);
  nlohmann::json summary = measures_json(system, m);
  // The stress --p sets: p, or sigma_zz (2D: sigma_yy) in a uniaxial cell.
  const bool uniaxial = o.protocol == "uniaxial";
  const double controlled = uniaxial ? m.stress(system.dim() - 1, system.dim() - 1) : m.pressure;
  const std::string controlled_name = uniaxial ? (system.dim() == 3 ? "sigma_zz" : "sigma_yy") : "p";
  summary.update({{"p_target", o.pressure},
                  {"stress_controlled", controlled_name},
                  {"pressure_deviation", std::abs(controlled - o.pressure) / o.pressure},
                  {"pressure_tolerance", o.pressure_tolerance},
                  {"force_tolerance", o.force_tolerance},
                  {"converged", r.converged},
                  {"equilibrium", equilibrium_json(r.verdict)},
                  {"diagnosis", r.diagnosis},
                  {"newton_iterations", r.newton_iterations},
                  {"newton_solver", r.newton_solver},
                  {"round_off_floor", r.round_off_floor},
                  {"cell", o.cell},
                  {"steps", r.steps},
                  {"wall_s", wall},
                  {"time_step_s", s.time_step},
                  {"resumed", resume != nullptr},
                  {"damping_per_s", gamma},
                  {"compression_rate_per_s", s.compression_rate},
                  {"compression_increments", r.compression_increments},
                  {"rejected_increments", r.rejected_increments},
                  {"protocol", o.protocol},
                  {"friction", o.friction == "on"},
                  {"relaxer", o.relaxer},
                  {"seed", o.seed},
                  {"force_distribution", {{"bin_width", fd.bin_width}, {"mean_force", fd.mean_force}, {"density", fd.density},
                                          {"overflow", fd.overflow}}}});
  out.write_summary(summary);
  if (!budget_spent) checkpoints.store().remove();  // the run has ended
  fmt::print("prepare: {} after {} steps ({:.1f} s): {} = {:.6g} (target {:.6g}), phi = {:.4f}, Z = {:.3f}, Z without rattlers = "
             "{:.3f}, unbalanced force ratio {:.2e} -> {}\n",
             r.converged ? "equilibrium" : "NOT converged", r.steps, wall, controlled_name, controlled, o.pressure, m.packing_fraction,
             m.coordination.Z, m.coordination.Z_nonrattler, m.unbalanced_force_ratio, o.out);
  if (!r.converged)
    throw PhysicsError(fmt::format("{} (last state saved in {}/packing.h5; raise --max-steps or loosen the tolerances)", r.diagnosis,
                                   o.out));
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto o = std::make_shared<PrepareOptions>();
  auto* cmd = app.add_subcommand("prepare", "Random gas -> jammed packing at a target pressure (docs/preparation.md)");
  cmd->add_option("--out", o->out, "output directory (packing.h5, summary.json, trajectory.csv, log.jsonl)");
  cmd->add_option("--N", o->n, "number of grains");
  cmd->add_option("--dim", o->dim, "2 or 3")->check(CLI::IsMember({2, 3}));
  cmd->add_option("--p", o->pressure, "target pressure p_t [Pa] (2D: [N/m])");
  cmd->add_option("--protocol", o->protocol,
                  "servo (hold p_t until equilibrium), relax (relax at fixed cell) or uniaxial (only the last axis strains, "
                  "until its stress sigma_zz is --p at equilibrium: force chains, Fig. 11a; fire: the enthalpy minimisation "
                  "with that cell, damped: relaxed compression increments)")
      ->check(CLI::IsMember({"servo", "relax", "uniaxial"}));
  cmd->add_option("--friction", o->friction, "tangential forces and friction during preparation: off or on")
      ->check(CLI::IsMember({"off", "on"}));
  cmd->add_option("--relaxer", o->relaxer,
                  "fire (enthalpy minimisation by FIRE 2.0 from the gas, then a Newton polish where frictionless) or "
                  "damped (the paper's damped dynamics and servo); default fire")
      ->check(CLI::IsMember({"damped", "fire"}));
  cmd->add_option("--seed", o->seed, "seed of the random gas");
  cmd->add_option("--aspect", o->aspect,
                  "side ratios of the cell, one per dimension (e.g. 8,1,1: an elongated sample for pulse experiments; "
                  "default a cube)")
      ->delimiter(',');
  cmd->add_option("--initial-phi", o->initial_phi, "packing fraction of the gas (default 0.3 in 3D, 0.5 in 2D)");
  cmd->add_option("--compression-rate", o->compression_rate,
                  "strain rate of the compression [1/s]; with fire, the cap on the cell's strain rate (default 1e-5 per model "
                  "time step)");
  cmd->add_option("--pressure-tolerance", o->pressure_tolerance,
                  "equilibrium: |p - p_t| / p_t below this (default 1e-8 with --relaxer fire and no friction, else 1e-3)");
  cmd->add_option("--force-tolerance", o->force_tolerance,
                  "equilibrium: force ratio (mean |F_i| over all grains / mean contact force; also the torque ratio) "
                  "below this (default 1e-10 with --relaxer fire and no friction, else 1e-5)");
  cmd->add_option("--fire-tolerance", o->fire_tolerance,
                  "expert: the force ratio at which FIRE hands over to the Newton polish (fire, frictionless)");
  cmd->add_option("--cell", o->cell,
                  "fire: isotropic (the cell keeps its shape, p -> p_t) or relaxed (every strain component free: "
                  "sigma -> p_t I, no shear stress)")
      ->check(CLI::IsMember({"isotropic", "relaxed"}));
  cmd->add_option("--max-steps", o->max_steps, "step budget over all stages");
  cmd->add_option("--max-time", o->max_time,
                  "wall-time budget [s] (0: none): when spent, the run writes a checkpoint and its last state and exits 1 "
                  "(continue with --resume)");
  cmd->add_option("--time-step", o->time_step,
                  "expert: the time step [s] instead of the model's a R_min (rho/mu)^(1/2); too large a step "
                  "is caught by the blow-up detection");
  o->model.add_to(*cmd);
  o->robustness.add_to(*cmd, "prepare");
  cmd->callback([o, cmd] {
    if (!o->robustness.resume.empty()) {
      RobustnessOptions::refuse_other_options(*cmd);
      resume_prepare(o->robustness.resume);
    } else if (o->out.empty()) {
      throw InputError("--out DIR is required (or --resume DIR to continue a stopped run)");
    } else {
      run_prepare(*o);
    }
  });
}

}  // namespace granpack::cli
