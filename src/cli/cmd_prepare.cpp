// granpack prepare: a random gas -> a jammed packing at the target pressure
// (SPEC §4, protocol/preparation.h). Writes packing.h5 (also when it fails:
// the last state, for inspection or a longer run), summary.json,
// trajectory.csv (p, phi, Z vs step: the compression path of Fig. coord a)
// and log.jsonl. Exits 1 with a diagnosis when equilibrium is not reached.
#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "cli/commands.h"
#include "cli/measures_json.h"
#include "cli/model_options.h"
#include "cli/run_output.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "io/state_file.h"
#include "measure/force_distribution.h"
#include "protocol/preparation.h"
#include "protocol/uniaxial_compression.h"

namespace granpack::cli {

namespace {

struct PrepareOptions {
  std::string out;
  std::size_t n = 10000;
  int dim = 3;
  double pressure = 1e5;
  std::string protocol = "servo", friction = "off", relaxer = "damped";
  std::uint64_t seed = 1;
  double initial_phi = 0.0;  // 0: 0.3 in 3D, 0.5 in 2D
  double compression_rate = 0.0;  // 0: 1e-5 per time step
  double pressure_tolerance = 1e-3, force_tolerance = 1e-5;
  std::uint64_t max_steps = 20000000;
  ModelOptions model;
};

// Densest packing fraction the compression can pass through (crystal).
double densest_phi(int dim) { return dim == 3 ? 0.74 : 0.91; }

void check_feasible(const PrepareOptions& o, const System& gas, const PreparationSettings& s) {
  // The neighbour list needs a cell at least two cut-offs wide at the densest state.
  const double side = std::pow(gas.particles().solid_volume(o.dim) / densest_phi(o.dim), 1.0 / o.dim);
  const double cutoff = 2.0 * gas.particles().max_radius() + gas.neighbors().skin();
  if (side < 2.0 * cutoff) {
    const double needed = static_cast<double>(o.n) * std::pow(2.0 * cutoff / side, o.dim);
    throw InputError(fmt::format("--N {}: too few grains: the {}D cell would shrink to {:.3g} m, less than two neighbour "
                                 "cut-offs ({:.3g} m); use at least {:.0f} grains",
                                 o.n, o.dim, side, 2.0 * cutoff, std::ceil(needed)));
  }
  // Reaching jamming (phi about 0.64 in 3D, 0.84 in 2D) from the gas takes at least this many steps.
  const double strain = std::log((o.dim == 3 ? 0.64 : 0.84) / o.initial_phi) / o.dim;
  const double minimum = strain / (s.compression_rate * s.time_step);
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

// --protocol uniaxial (Fig. chains a): the gas compressed along the last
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
  r.compression_increments = ur.increments;
  r.rejected_increments = ur.rejected_increments;
  return r;
}

void run_prepare(PrepareOptions o) {
  if (!(o.pressure > 0.0)) throw InputError(fmt::format("--p {}: the target pressure must be > 0 [Pa] (2D: [N/m])", o.pressure));
  if (o.n == 0) throw InputError("--N 0: need at least one grain");
  if (o.protocol == "uniaxial" && o.relaxer == "fire")
    throw InputError("--protocol uniaxial --relaxer fire: the uniaxial compression runs the damped dynamics only");
  if (o.initial_phi == 0.0) o.initial_phi = o.dim == 3 ? 0.3 : 0.5;
  if (!(o.initial_phi > 0.0 && o.initial_phi <= (o.dim == 3 ? 0.35 : 0.55)))
    throw InputError(fmt::format("--initial-phi {}: must lie in (0, {}] (random sequential addition of the gas)", o.initial_phi,
                                 o.dim == 3 ? 0.35 : 0.55));
  if (!(o.pressure_tolerance > 0.0)) throw InputError(fmt::format("--pressure-tolerance {}: must be > 0", o.pressure_tolerance));
  if (!(o.force_tolerance > 0.0)) throw InputError(fmt::format("--force-tolerance {}: must be > 0", o.force_tolerance));
  Model model = build_model(o.model);
  model.config.finish();
  const bool frictional = o.friction == "on";
  ContactLaw law = frictional ? model.law : ContactLaw::frictionless(model.material);
  if (frictional && !law.has_tangential()) law.tangential = TangentialLaw::Mindlin;

  System system = make_gas_system(model, o.n, o.dim, o.initial_phi, o.seed, law);
  PreparationSettings s;
  s.target_pressure = o.pressure;
  s.protocol = o.protocol == "relax" ? PrepProtocol::Relax : PrepProtocol::Servo;
  s.relaxer = o.relaxer == "fire" ? Relaxer::Fire : Relaxer::Damped;
  s.time_step = model_time_step(model, system);
  s.compression_rate = o.compression_rate > 0.0 ? o.compression_rate : 1e-5 / s.time_step;
  // Global damping: the configured one, or 2e-3 per time step (about a tenth
  // of the contact frequency of a dense packing at 100 kPa).
  const double gamma = model.dynamics.damping > 0.0 ? model.dynamics.damping : 2e-3 / s.time_step;
  s.damping = {gamma, model.dynamics.rotational_damping > 0.0 ? model.dynamics.rotational_damping : gamma};
  s.pressure_tolerance = o.pressure_tolerance;
  s.force_tolerance = o.force_tolerance;
  s.max_steps = o.max_steps;
  check_feasible(o, system, s);

  RunOutput out(o.out, "prepare");
  const auto t0 = std::chrono::steady_clock::now();
  const PreparationResult r = o.protocol == "uniaxial" ? prepare_uniaxially(system, s, out)
                                                       : prepare_packing(system, s, [&](const TrajectoryPoint& t) {
    out.log({{"step", t.step}, {"stage", t.stage}, {"p", t.pressure}, {"phi", t.phi}, {"Z", t.Z}, {"Z_nonrattler", t.Z_nonrattler},
             {"unbalanced_force_ratio", t.unbalanced_force_ratio}});
    out.progress(fmt::format("prepare: step {} [{}] p = {:.4g} (target {:.4g}), phi = {:.4f}, Z = {:.3f}, unbalanced {:.2e}",
                             t.step, t.stage, t.pressure, o.pressure, t.phi, t.Z_nonrattler, t.unbalanced_force_ratio));
  });
  out.end_progress();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  io::RunRecord record;
  record.material = model.material;
  record.time_step = s.time_step;
  record.config = model.config.source_text();
  nlohmann::json protocol = {{"name", "prepare"}, {"protocol", o.protocol}, {"friction", o.friction}, {"relaxer", o.relaxer},
                             {"p_target", o.pressure}, {"seed", o.seed}, {"converged", r.converged}};
  record.protocol = protocol.dump();
  io::write_state_file(out.file("packing.h5"), system, record);
  io::write_text_atomically(out.file("trajectory.csv"), trajectory_csv(r.trajectory));

  const auto contacts = contact_records(system);  // the forces of the last step: nothing is recomputed
  const PackingMeasures m = measure_packing(system, contacts);
  const ForceDistribution fd = normal_force_distribution(contacts);
  nlohmann::json summary = measures_json(system, m);
  summary.update({{"p_target", o.pressure},
                  {"pressure_deviation", std::abs(m.pressure - o.pressure) / o.pressure},
                  {"pressure_tolerance", o.pressure_tolerance},
                  {"force_tolerance", o.force_tolerance},
                  {"converged", r.converged},
                  {"diagnosis", r.diagnosis},
                  {"steps", r.steps},
                  {"wall_s", wall},
                  {"time_step_s", s.time_step},
                  {"damping_per_s", gamma},
                  {"compression_rate_per_s", s.compression_rate},
                  {"compression_increments", r.compression_increments},
                  {"rejected_increments", r.rejected_increments},
                  {"protocol", o.protocol},
                  {"friction", frictional},
                  {"relaxer", o.relaxer},
                  {"seed", o.seed},
                  {"force_distribution", {{"bin_width", fd.bin_width}, {"mean_force", fd.mean_force}, {"density", fd.density},
                                          {"overflow", fd.overflow}}}});
  out.write_summary(summary);
  fmt::print("prepare: {} after {} steps ({:.1f} s): p = {:.6g} (target {:.6g}), phi = {:.4f}, Z = {:.3f}, Z without rattlers = "
             "{:.3f}, unbalanced force ratio {:.2e} -> {}\n",
             r.converged ? "equilibrium" : "NOT converged", r.steps, wall, m.pressure, o.pressure, m.packing_fraction,
             m.coordination.Z, m.coordination.Z_nonrattler, m.unbalanced_force_ratio, o.out);
  if (!r.converged)
    throw PhysicsError(fmt::format("{} (last state saved in {}/packing.h5; raise --max-steps or loosen the tolerances)", r.diagnosis,
                                   o.out));
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto o = std::make_shared<PrepareOptions>();
  auto* cmd = app.add_subcommand("prepare", "Random gas -> jammed packing at a target pressure (SPEC §4)");
  cmd->add_option("--out", o->out, "output directory (packing.h5, summary.json, trajectory.csv, log.jsonl)")->required();
  cmd->add_option("--N", o->n, "number of grains");
  cmd->add_option("--dim", o->dim, "2 or 3")->check(CLI::IsMember({2, 3}));
  cmd->add_option("--p", o->pressure, "target pressure p_t [Pa] (2D: [N/m])");
  cmd->add_option("--protocol", o->protocol,
                  "servo (hold p_t until equilibrium), relax (relax at fixed cell) or uniaxial (compress along the last "
                  "axis in relaxed increments until its relaxed stress reaches --p, damped dynamics: force chains, Fig. chains a)")
      ->check(CLI::IsMember({"servo", "relax", "uniaxial"}));
  cmd->add_option("--friction", o->friction, "tangential forces and friction during preparation: off or on")
      ->check(CLI::IsMember({"off", "on"}));
  cmd->add_option("--relaxer", o->relaxer, "damped (the paper's dynamics) or fire (accelerated, frictionless only)")
      ->check(CLI::IsMember({"damped", "fire"}));
  cmd->add_option("--seed", o->seed, "seed of the random gas");
  cmd->add_option("--initial-phi", o->initial_phi, "packing fraction of the gas (default 0.3 in 3D, 0.5 in 2D)");
  cmd->add_option("--compression-rate", o->compression_rate, "strain rate of the compression [1/s] (default 1e-5 per step)");
  cmd->add_option("--pressure-tolerance", o->pressure_tolerance, "equilibrium: |p - p_t| / p_t below this");
  cmd->add_option("--force-tolerance", o->force_tolerance, "equilibrium: unbalanced-force ratio below this");
  cmd->add_option("--max-steps", o->max_steps, "step budget over all stages");
  o->model.add_to(*cmd);
  cmd->callback([o] { run_prepare(*o); });
}

}  // namespace granpack::cli
