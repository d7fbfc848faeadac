// granpack bench: particle-steps per second of the damped Hertz–Mindlin
// dynamics on a dense frictional packing, with each requested thread count
// (docs/performance.md). --N builds the benchmark packing
// (glass, bidisperse, compressed frictionless to p about 1 MPa, phi about
// 0.64, then friction switched on); --in times a given packing. Every
// thread count starts from the same state; the final states are compared
// bit for bit and the result is reported. --out also writes the start
// state as packing.h5 and packing.data, which bench/peers/lammps feeds to
// LAMMPS.
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "cli/run_output.h"
#include "core/error.h"
#include "core/thread_governor.h"
#include "dynamics/step_monitor.h"
#include "dynamics/time_step.h"
#include "io/lammps_data.h"
#include "io/packing_input.h"
#include "measure/packing_measures.h"
#include "protocol/compression.h"

namespace granpack::cli {

namespace {

struct BenchOptions {
  std::string in, out;
  std::size_t n = 10000;
  int dim = 3;
  double pressure = 1e6;
  std::uint64_t steps = 2000, seed = 1;
  std::vector<std::string> threads{"1", "2", "auto"};
  bool json = false, competing_load = false;
  ModelOptions model;
};

System build_bench_packing(const BenchOptions& o, const Model& model, double& dt) {
  System system = make_gas_system(model, o.n, o.dim, o.dim == 3 ? 0.3 : 0.5, o.seed, ContactLaw::frictionless(model.material));
  dt = model_time_step(model, system);
  // A quick, loose preparation: the benchmark only needs a dense, loaded
  // contact network (`granpack prepare` makes equilibrium packings).
  CompressionSettings c;
  c.target_pressure = o.pressure;
  c.time_step = dt;
  c.max_strain_per_step = 2e-5;
  c.damping.translational = c.damping.rotational = 0.01 / dt;
  c.pressure_tolerance = 0.05;
  c.force_tolerance = 0.05;
  c.max_steps = 100000;
  const CompressionResult r = compress_to_pressure(system, c);
  if (r.pressure < 0.5 * o.pressure)
    throw PhysicsError(fmt::format("bench packing reached only p = {:.4g} Pa of {} Pa in {} steps", r.pressure, o.pressure, r.steps));
  ContactLaw frictional = model.law;
  if (!frictional.has_tangential()) frictional.tangential = TangentialLaw::Mindlin;
  system.set_law(frictional);
  system.clear_history();
  for (auto& w : system.particles().velocity) w.setZero();
  for (auto& w : system.particles().omega) w.setZero();
  return system;
}

// A CPU-bound process beside the timed runs (--competing-load): a forked
// child that spins until it is killed, and dies with its parent.
class CompetingLoad {
 public:
  CompetingLoad() : pid_(fork()) {
    if (pid_ < 0) throw PhysicsError("--competing-load: fork failed");
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      volatile std::uint64_t spin = 0;
      for (;;) spin = spin + 1;
    }
  }
  ~CompetingLoad() {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  CompetingLoad(const CompetingLoad&) = delete;
  CompetingLoad& operator=(const CompetingLoad&) = delete;

 private:
  pid_t pid_;
};

struct Timing {
  std::string threads;  // "1", "2", ... or "auto" (the governor's choice, core/thread_governor.h)
  double wall_s, particle_steps_per_s;
  std::uint64_t neighbor_builds;
  int threads_at_end;  // the count the last steps ran with
};

// Advances `system` (a copy of the start state) by `steps` undamped steps.
// With the blow-up detection the commands run with (dynamics/step_monitor.h).
Timing time_run(System& system, double dt, std::uint64_t steps, const std::string& threads) {
  apply_thread_policy(parse_thread_policy(threads, "--threads"));
  StepMonitor monitor{BlowUpLimits{}};
  const ScopedStepMonitor monitoring(monitor);
  const std::uint64_t builds0 = system.neighbor_builds();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t s = 0; s < steps; ++s) velocity_verlet_step(system, dt, Mat3::Zero(), GlobalDamping{});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {threads, wall, static_cast<double>(system.size()) * static_cast<double>(steps) / wall,
          system.neighbor_builds() - builds0, thread_governor().chosen()};
}

bool same_state(const System& a, const System& b) {
  const Particles &p = a.particles(), &q = b.particles();
  return p.position == q.position && p.velocity == q.velocity && p.omega == q.omega && p.force == q.force &&
         a.history() == b.history();
}

void run_bench(const BenchOptions& o, const CLI::App& cmd) {
  const Model model = build_model(o.model);
  model.config.finish();
  if (o.steps == 0) throw InputError("--steps 0: need at least one step");
  for (const std::string& t : o.threads) parse_thread_policy(t, "--threads");
  const bool from_file = cmd.count("--in") > 0;
  double dt = 0.0;
  std::optional<io::LoadedState> loaded;
  if (from_file) {
    loaded.emplace(io::load_packing(o.in, {model.material, model.law, model.dynamics.skin_fraction, o.dim}));
    dt = loaded->record.time_step > 0.0
             ? loaded->record.time_step
             : model_time_step(model, loaded->system);
  } else {
    if (o.n < 2) throw InputError(fmt::format("--N {}: need at least 2 grains", o.n));
    if (!(o.pressure > 0.0)) throw InputError(fmt::format("--p {}: must be > 0 [Pa]", o.pressure));
  }
  System start = from_file ? std::move(loaded->system) : build_bench_packing(o, model, dt);
  prime_forces(start);
  const PackingMeasures m = measure_packing(start);

  std::vector<Timing> timings;
  std::optional<System> first_end;
  bool identical = true;
  std::optional<CompetingLoad> load;
  if (o.competing_load) load.emplace();
  for (const std::string& t : o.threads) {
    System end = start;
    timings.push_back(time_run(end, dt, o.steps, t));
    if (!first_end)
      first_end.emplace(std::move(end));
    else
      identical = identical && same_state(*first_end, end);
  }

  nlohmann::json runs = nlohmann::json::array();
  const double first = timings.front().particle_steps_per_s;
  for (const Timing& t : timings)
    runs.push_back({{"threads", t.threads}, {"wall_s", t.wall_s}, {"particle_steps_per_s", t.particle_steps_per_s},
                    {"over_first", t.particle_steps_per_s / first}, {"neighbor_builds", t.neighbor_builds},
                    {"threads_at_end", t.threads_at_end}});
  nlohmann::json result = {
      {"particle_steps_per_s", first},
      {"threads", timings.front().threads},
      {"runs", runs},
      {"competing_load", o.competing_load},
      {"identical_across_threads", identical},
      {"N", start.size()}, {"dim", start.dim()}, {"steps", o.steps}, {"time_step_s", dt},
      {"p", m.pressure}, {"phi", m.packing_fraction}, {"Z", m.coordination.Z},
      {"contact_law", start.law().describe()},
      {"source", from_file ? o.in : fmt::format("generated: N={} p={} seed={}", o.n, o.pressure, o.seed)},
  };
  if (!o.out.empty()) {
    RunOutput out(o.out, "bench");
    io::RunRecord record;
    record.material = model.material;
    record.time_step = dt;
    record.protocol = nlohmann::json{{"name", "bench"}, {"pressure", o.pressure}, {"seed", o.seed}}.dump();
    io::write_state_file(out.file("packing.h5"), start, record);
    io::write_lammps_data(out.file("packing.data"), start.cell(), start.particles());
    out.write_summary(result);
  }
  if (o.json) {
    fmt::print("{}\n", result.dump());
    return;
  }
  fmt::print("bench: N = {}, {} steps, p = {:.4g} Pa, phi = {:.4f}, Z = {:.3f}, {}\n", start.size(), o.steps, m.pressure,
             m.packing_fraction, m.coordination.Z, start.law().describe());
  if (o.competing_load) fmt::print("  with one competing CPU-bound process\n");
  for (const Timing& t : timings)
    fmt::print("  threads {:>4}: {:.3e} particle-steps/s, {:.2f}x the first ({:.2f} s, {} neighbour builds{})\n", t.threads,
               t.particle_steps_per_s, t.particle_steps_per_s / first, t.wall_s, t.neighbor_builds,
               t.threads == "auto" ? fmt::format(", ending on {}", t.threads_at_end) : "");
  fmt::print("  final states {} across thread counts\n", identical ? "bitwise identical" : "DIFFER");
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "Particle-steps per second of the Hertz-Mindlin dynamics, per thread count");
  auto* in = cmd->add_option("--in", options->in, "time this packing (packing.h5 or LAMMPS dump) instead of building one");
  cmd->add_option("--N", options->n, "grains of the generated packing")->excludes(in);
  cmd->add_option("--p", options->pressure, "pressure of the generated packing [Pa]")->excludes(in);
  cmd->add_option("--seed", options->seed, "seed of the generated packing")->excludes(in);
  cmd->add_option("--dim", options->dim, "2 or 3")->check(CLI::IsMember({2, 3}));
  cmd->add_option("--steps", options->steps, "timed steps per thread count");
  cmd->add_option("--threads", options->threads, "thread counts to time, each a count or auto (default 1,2,auto)")
      ->delimiter(',');
  cmd->add_flag("--competing-load", options->competing_load,
                "time with one other CPU-bound process running (a spinning child process)");
  cmd->add_flag("--json", options->json, "print one JSON object {\"particle_steps_per_s\": ...} on stdout");
  cmd->add_option("--out", options->out, "also write packing.h5, packing.data (for bench/peers/lammps), summary.json");
  options->model.add_to(*cmd);
  cmd->callback([options, cmd] { run_bench(*options, *cmd); });
}

}  // namespace granpack::cli
