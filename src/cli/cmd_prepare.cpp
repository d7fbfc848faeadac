// granpack prepare: a random gas -> a jammed packing at the target pressure
// (docs/preparation.md; the work: workflow/prepare_job.h). Writes
// packing.h5 (also when it fails: the last state, for inspection or a longer
// run), summary.json, trajectory.csv (p, phi, Z vs step: the compression
// path of Fig. 3a) and log.jsonl. Exits 1 with a diagnosis when equilibrium
// is not reached.
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "cli/checkpointer.h"
#include "cli/commands.h"
#include "cli/parse_errors.h"
#include "cli/model_options.h"
#include "cli/run_output.h"
#include "cli/signals.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "io/state_file.h"
#include "workflow/prepare_job.h"

namespace granpack::cli {

namespace {

struct PrepareOptions {
  std::string out;
  PrepareRequest request;
  ModelOptions model;
  RobustnessOptions robustness;
};

// What a checkpoint must hold to finish the run as it was started.
nlohmann::json options_json(const PrepareOptions& o, const PreparationSettings& s) {
  return {{"out", o.out}, {"request", o.request}, {"settings", s}, {"robustness", o.robustness}};
}

std::string trajectory_csv(const std::vector<TrajectoryPoint>& points) {
  std::string out = "step,stage,p,phi,Z,Z_nonrattler,unbalanced_force_ratio\n";
  for (const auto& t : points)
    out += fmt::format("{},{},{:.10g},{:.10g},{:.6g},{:.6g},{:.6g}\n", t.step, t.stage, t.pressure, t.phi, t.Z, t.Z_nonrattler,
                       t.unbalanced_force_ratio);
  return out;
}

void finish_prepare(const PrepareOptions& o, const PreparationSettings& s, io::RunRecord record, System& system,
                    PreparationResume* resume, std::uint64_t generation);

void run_prepare(PrepareOptions o) {
  Model model = build_model(o.model);
  model.config.finish();
  PreparationPlan plan = plan_preparation(o.request, model, o.robustness.limits());
  o.request = plan.request;
  parse_cadence(o.robustness.checkpoint_every);
  finish_prepare(o, plan.settings, std::move(plan.record), plan.system, nullptr, 0);
}

void resume_prepare(const std::string& dir) {
  ResumedRun run = read_resumable(dir, "prepare");
  PrepareOptions o;
  o.out = dir;
  run.options.at("request").get_to(o.request);
  run.options.at("robustness").get_to(o.robustness);
  const auto s = run.options.at("settings").get<PreparationSettings>();
  io::RunRecord record = run.checkpoint.state.record;
  PreparationResume resume{std::move(run.progress), std::move(run.checkpoint.extras)};
  finish_prepare(o, s, std::move(record), run.checkpoint.state.system, &resume, run.checkpoint.generation);
}

// Runs (or continues) the preparation with checkpoints and blow-up
// detection, then writes the outputs.
void finish_prepare(const PrepareOptions& o, const PreparationSettings& s, io::RunRecord record, System& system,
                    PreparationResume* resume, std::uint64_t generation) {
  const PrepareRequest& request = o.request;
  RunOutput out(o.out, "prepare");
  const StopSignals signals;
  RunCheckpointer checkpoints(o.out, "prepare", parse_cadence(o.robustness.checkpoint_every), record, options_json(o, s));
  if (resume) checkpoints.resumed_at(system, generation);  // its log starts anew: the resumed run replays its trajectory into it
  checkpoints.set_wall_budget(request.max_time);
  const auto t0 = std::chrono::steady_clock::now();
  PreparationRun run;
  try {
    run = run_preparation(
        system, request, s, record, o.robustness.limits(),
        [&](const nlohmann::json& line, const std::string& status) {
          out.log(line);
          out.progress(status);
        },
        &checkpoints, resume);
  } catch (const RunInterrupted& e) {
    out.end_progress();
    fmt::print("{}\n", e.what());
    return;
  } catch (const BlowUpError& e) {
    out.end_progress();
    throw BlowUpError(fmt::format("{}. The last good checkpoint is kept: {}", e.what(), checkpoints.store().state_path().string()));
  }
  const PreparationResult& r = run.result;
  out.end_progress();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  record.protocol = protocol_record(request, r.converged);
  io::write_state_file(out.file("packing.h5"), system, record);
  io::write_text_atomically(out.file("trajectory.csv"), trajectory_csv(r.trajectory));
  const nlohmann::json summary = preparation_summary(system, request, s, r, wall, resume != nullptr);
  out.write_summary(summary);
  auto number = [&](const char* key) { return summary[key].is_number() ? summary[key].get<double>() : NAN; };
  if (!run.budget_spent) checkpoints.store().remove();  // the run has ended
  fmt::print("prepare: {} after {} steps ({:.1f} s): {} = {:.6g} (target {:.6g}), phi = {:.4f}, Z = {:.3f}, Z without rattlers = "
             "{:.3f}, unbalanced force ratio {:.2e}, {} -> {}\n",
             r.converged ? "equilibrium" : "NOT converged", r.steps, wall, summary["stress_controlled"].get<std::string>(),
             number("stress_controlled_value"), *request.p, number("phi"), number("Z"), number("Z_nonrattler"),
             number("unbalanced_force_ratio"), structure_line(summary), o.out);
  if (!r.converged)
    throw PhysicsError(fmt::format("{} (last state saved in {}/packing.h5; raise --max-steps or loosen the tolerances)", r.diagnosis,
                                   o.out));
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto o = std::make_shared<PrepareOptions>();
  auto* cmd = app.add_subcommand("prepare", "Random gas -> jammed packing at a target pressure (docs/preparation.md)");
  cmd->add_option("--out", o->out, "output directory (packing.h5, summary.json, trajectory.csv, log.jsonl)");
  cmd->add_option("--N", o->request.N, "number of grains")->transform(whole_number())->capture_default_str();
  cmd->add_option("--dim", o->request.dim, "2 or 3")->check(CLI::IsMember({2, 3}))->capture_default_str();
  cmd->add_option("--p", o->request.p,
                  "target pressure p_t [Pa] (2D: a line pressure [N/m]); default 1e5 Pa, in 2D 20 N/m (docs/preparation.md "
                  "\"Pressures\": 3D's 10 kPa - 100 MPa are 2 - 2e4 N/m in 2D)");
  cmd->add_option("--protocol", o->request.protocol,
                  "servo (hold p_t until equilibrium), relax (relax at fixed cell) or uniaxial (only the last axis strains, "
                  "until its stress sigma_zz is --p at equilibrium: force chains, Fig. 11a; fire: the enthalpy minimisation "
                  "with that cell, damped: relaxed compression increments)")
      ->check(CLI::IsMember({"servo", "relax", "uniaxial"}));
  cmd->add_option("--friction", o->request.friction, "tangential forces and friction during preparation: off or on")
      ->check(CLI::IsMember({"off", "on"}));
  cmd->add_option("--relaxer", o->request.relaxer,
                  "fire (enthalpy minimisation by FIRE 2.0 from the gas, then a Newton polish where frictionless) or "
                  "damped (the paper's damped dynamics and servo); default fire")
      ->check(CLI::IsMember({"damped", "fire"}));
  cmd->add_option("--seed", o->request.seed, "seed of the random gas");
  add_number_list(*cmd, "--aspect", o->request.aspect,
                  "side ratios of the cell, one per dimension (e.g. 24,1,1: an elongated sample for pulse experiments; "
                  "default a cube)");
  cmd->add_option("--initial-phi", o->request.initial_phi, "packing fraction of the gas (default 0.3 in 3D, 0.5 in 2D)");
  cmd->add_option("--compression-rate", o->request.compression_rate,
                  "strain rate of the compression [1/s]; with fire, the cap on the cell's strain rate (default 1e-5 per model "
                  "time step)");
  cmd->add_option("--pressure-tolerance", o->request.pressure_tolerance,
                  "equilibrium: |p - p_t| / p_t below this (default 1e-8 with --relaxer fire and no friction, else 1e-3)");
  cmd->add_option("--force-tolerance", o->request.force_tolerance,
                  "equilibrium: force ratio (mean |F_i| over all grains / mean contact force; also the torque ratio) "
                  "below this (default 1e-10 with --relaxer fire and no friction, else 1e-5)");
  cmd->add_option("--fire-tolerance", o->request.fire_tolerance,
                  "expert: the force ratio at which FIRE hands over to the Newton polish (fire, frictionless)");
  cmd->add_option("--cell", o->request.cell,
                  "fire: isotropic (the cell keeps its shape, p -> p_t) or relaxed (every strain component free: "
                  "sigma -> p_t I, no shear stress)")
      ->check(CLI::IsMember({"isotropic", "relaxed"}));
  cmd->add_option("--max-steps", o->request.max_steps, "step budget over all stages")
      ->transform(whole_number())
      ->capture_default_str();
  cmd->add_option("--max-time", o->request.max_time,
                  "wall-time budget [s] (0: none): when spent, the run writes a checkpoint and its last state and exits 1 "
                  "(continue with --resume)");
  cmd->add_option("--time-step", o->request.time_step,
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
