// granpack bench: particle-steps per second of the damped Hertz–Mindlin
// dynamics on a dense frictional packing, with each requested thread count
// (docs/performance.md). --N builds the benchmark packing
// (glass, bidisperse, compressed frictionless to p about 1 MPa, phi about
// 0.64, then friction switched on; above 20000 grains a tiling of one);
// --in times a given packing. Every thread count starts from the same
// state, read back from a state file so that one System is held at a time;
// the final states are compared bit for bit (by digest) and the result is
// reported. --out keeps the start state as packing.h5 and packing.data,
// which bench/peers/lammps feeds to LAMMPS.
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "cli/run_output.h"
#include "core/error.h"
#include "core/memory_estimate.h"
#include "dynamics/parallel.h"
#include "core/tiling.h"
#include "workflow/thread_options.h"
#include "dynamics/step_monitor.h"
#include "dynamics/time_step.h"
#include "io/lammps_data.h"
#include "io/packing_input.h"
#include "measure/packing_measures.h"
#include "protocol/compression.h"
#include "workflow/model_system.h"

namespace granpack::cli {

namespace {

// The default pressure in 2D is a line pressure: 1 MPa times a grain's
// diameter (0.2 mm) is 200 N/m; 10^6 N/m would crush the discs.
constexpr double kDefaultPressure3D = 1e6, kDefaultLinePressure2D = 200.0;

struct BenchOptions {
  std::string in, out;
  std::size_t n = 10000;
  int dim = 3;
  double pressure = kDefaultPressure3D;
  std::uint64_t steps = 2000, seed = 1;
  std::vector<std::string> threads{"1", "2", "auto"};
  bool json = false, competing_load = false;
  ModelOptions model;
};

// Above this many grains the packing is a tiling of a smaller one
// (core/tiling.h): compressing a million grains from a gas would take hours.
constexpr std::size_t kLargestCompressed = 20000;

// Copies per edge for n grains: the smallest k with n / k^D <= kLargestCompressed.
int tiles_per_edge(std::size_t n, int dim) {
  int k = 1;
  while (static_cast<double>(n) / std::pow(k, dim) > static_cast<double>(kLargestCompressed)) ++k;
  return k;
}

// Grains of the compressed packing that the generated one tiles.
std::size_t generated_base(const BenchOptions& o) {
  return static_cast<std::size_t>(std::llround(static_cast<double>(o.n) / std::pow(tiles_per_edge(o.n, o.dim), o.dim)));
}

System compressed_bench_packing(const BenchOptions& o, const Model& model, std::size_t n, double& dt) {
  System system = make_gas_system(model, n, o.dim, o.dim == 3 ? 0.3 : 0.5, o.seed, ContactLaw::frictionless(model.material));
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
    throw PhysicsError(fmt::format("bench packing reached only p = {:.4g} of {} in {} steps", r.pressure, o.pressure, r.steps));
  ContactLaw frictional = model.law;  // Hertz-Mindlin, unless --tangential off asks for none
  if (!frictional.has_tangential() && !o.model.tangential) frictional.tangential = TangentialLaw::Mindlin;
  system.set_law(frictional);
  system.clear_history();
  for (auto& w : system.particles().velocity) w.setZero();
  for (auto& w : system.particles().omega) w.setZero();
  return system;
}

// The generated packing: compressed, or for more than kLargestCompressed
// grains a tiling of a compressed one with N / k^D grains (so N is met when
// it is such a product, e.g. 10^6 = 15625 x 4^3). A tiling's pressure,
// packing fraction and coordination are its tile's, and are measured there
// (into tile_measures): measuring a million grains would take 600 MB.
System build_bench_packing(const BenchOptions& o, const Model& model, double& dt,
                           std::optional<PackingMeasures>& tile_measures) {
  const int k = tiles_per_edge(o.n, o.dim);
  System base = compressed_bench_packing(o, model, generated_base(o), dt);
  if (k == 1) return base;
  prime_forces(base);
  tile_measures = measure_packing(base);
  TiledPacking tiled = tile_packing(base.cell(), base.particles(), {k, k, o.dim == 3 ? k : 1});
  return System(tiled.cell, std::move(tiled.particles), base.law(), base.neighbors().skin());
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
  std::string threads;  // "1", "2", ... or "auto" (the governor's choice, dynamics/thread_governor.h)
  double wall_s, particle_steps_per_s;
  std::uint64_t neighbor_builds;
  int threads_at_end;  // the count the step loops ran with at the end (1 below parallel_min_grains)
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
          system.neighbor_builds() - builds0, parallel_threads(system.size())};
}

// FNV-1a over the bits of the end state (positions, velocities, spins,
// forces, springs): equal digests are equal states, without keeping one.
std::uint64_t state_digest(const System& system) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&h](const std::vector<Vec3>& v) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t k = 0; k < v.size() * sizeof(Vec3); ++k) h = (h ^ bytes[k]) * 1099511628211ull;
  };
  const Particles& p = system.particles();
  add(p.position);
  add(p.velocity);
  add(p.omega);
  add(p.force);
  add(system.history());
  return h;
}

std::string generated_source(const BenchOptions& o, std::size_t n) {
  const std::string made = fmt::format("generated: N={} p={} seed={}", generated_base(o), o.pressure, o.seed);
  if (n == generated_base(o)) return made;
  const int k = tiles_per_edge(o.n, o.dim);
  return fmt::format("{}, tiled {} x {}{} to N = {}", made, k, k, o.dim == 3 ? fmt::format(" x {}", k) : "", n);
}

// A private directory under TMPDIR, removed with everything in it.
struct ScratchDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / fmt::format("granpack-bench-{}", static_cast<long>(getpid()));
  ScratchDir() { std::filesystem::create_directories(path); }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

// What the report needs of the start state.
struct BenchStart {
  std::size_t n;
  int dim;
  std::string law;
  PackingMeasures measures;
  double dt;
};

// Builds (or reads) the start state and writes it to `file` (and, with
// --out, packing.data); the System is gone when this returns.
BenchStart write_start(const BenchOptions& o, bool from_file, const Model& model, const std::filesystem::path& file,
                       std::optional<RunOutput>& out) {
  double dt = 0.0;
  std::optional<io::LoadedState> loaded;
  if (from_file) {
    loaded.emplace(io::load_packing(o.in, {model.material, model.law, model.dynamics.skin_fraction, o.dim, o.model.overrides()}));
    dt = loaded->record.time_step > 0.0 ? loaded->record.time_step : model_time_step(model, loaded->system);
  }
  std::optional<PackingMeasures> tile_measures;
  System start = from_file ? std::move(loaded->system) : build_bench_packing(o, model, dt, tile_measures);
  loaded.reset();
  prime_forces(start);
  io::RunRecord record;
  record.material = model.material;
  record.time_step = dt;
  record.protocol = nlohmann::json{{"name", "bench"}, {"pressure", o.pressure}, {"seed", o.seed}}.dump();
  io::write_state_file(file, start, record);
  if (out) io::write_lammps_data(out->file("packing.data"), start.cell(), start.particles());
  return {start.size(), start.dim(), start.law().describe(), tile_measures ? *tile_measures : measure_packing(start), dt};
}

void print_bench(const BenchOptions& o, bool from_file, const BenchStart& start, const std::vector<Timing>& timings,
                 bool identical) {
  const PackingMeasures& m = start.measures;
  fmt::print("bench: N = {}, {} steps, p = {:.4g} {}, phi = {:.4f}, Z = {:.3f}, {}\n", start.n, o.steps, m.pressure,
             start.dim == 3 ? "Pa" : "N/m", m.packing_fraction, m.coordination.Z, start.law);
  if (!from_file && start.n != generated_base(o)) fmt::print("  {}\n", generated_source(o, start.n));
  if (o.competing_load) fmt::print("  with one competing CPU-bound process\n");
  const double first = timings.front().particle_steps_per_s;
  for (const Timing& t : timings)
    fmt::print("  threads {:>4}: {:.3e} particle-steps/s, {:.2f}x the first ({:.2f} s, {} neighbour builds{})\n", t.threads,
               t.particle_steps_per_s, t.particle_steps_per_s / first, t.wall_s, t.neighbor_builds,
               t.threads == "auto" ? fmt::format(", ending on {}", t.threads_at_end) : "");
  fmt::print("  final states {} across thread counts\n", identical ? "bitwise identical" : "DIFFER");
}

void run_bench(BenchOptions o, const CLI::App& cmd) {
  if (cmd.count("--p") == 0) o.pressure = o.dim == 3 ? kDefaultPressure3D : kDefaultLinePressure2D;
  const Model model = build_model(o.model);
  model.config.finish();
  if (o.steps == 0) throw InputError("--steps 0: need at least one step");
  for (const std::string& t : o.threads) parse_thread_policy(t, "--threads");
  const bool from_file = cmd.count("--in") > 0;
  if (!from_file) {
    if (o.n < 2) throw InputError(fmt::format("--N {}: need at least 2 grains", o.n));
    if (!(o.pressure > 0.0)) throw InputError(fmt::format("--p {}: must be > 0 [Pa; N/m in 2D]", o.pressure));
    require_memory(fmt::format("--N {}", o.n), system_memory(static_cast<double>(o.n), o.dim, model.dynamics.skin_fraction));
  }
  // Only one System is held while timing (a million grains in 1 GiB): the
  // start is written to a state file and read back for each thread count.
  std::optional<RunOutput> out;
  if (!o.out.empty()) out.emplace(o.out, "bench");
  const ScratchDir scratch;
  const std::filesystem::path start_file = out ? out->file("packing.h5") : scratch.path / "start.h5";
  const BenchStart start = write_start(o, from_file, model, start_file, out);
  const std::size_t n = start.n;
  const double dt = start.dt;
  const PackingMeasures& m = start.measures;

  std::vector<Timing> timings;
  std::optional<std::uint64_t> first_digest;
  bool identical = true;
  std::optional<CompetingLoad> load;
  if (o.competing_load) load.emplace();
  for (const std::string& t : o.threads) {
    System run = io::load_packing(start_file, {model.material, model.law, model.dynamics.skin_fraction, o.dim, {}}).system;  // its law is the run's
    timings.push_back(time_run(run, dt, o.steps, t));
    const std::uint64_t digest = state_digest(run);
    if (!first_digest) first_digest = digest;
    identical = identical && digest == *first_digest;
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
      {"N", n}, {"dim", start.dim}, {"steps", o.steps}, {"time_step_s", dt},
      {"p", m.pressure}, {"phi", m.packing_fraction}, {"Z", m.coordination.Z},
      {"contact_law", start.law},
      {"source", from_file ? o.in : generated_source(o, n)},
  };
  if (out) out->write_summary(result);
  if (o.json) {
    fmt::print("{}\n", result.dump());
    return;
  }
  print_bench(o, from_file, start, timings, identical);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "Particle-steps per second of the Hertz-Mindlin dynamics, per thread count");
  auto* in = cmd->add_option("--in", options->in, "time this packing (packing.h5 or LAMMPS dump) instead of building one");
  cmd->add_option("--N", options->n, "grains of the generated packing (above 20000: a compressed one tiled k x k x k)")
      ->excludes(in);
  cmd->add_option("--p", options->pressure,
                  "pressure of the generated packing [Pa; N/m in 2D] (default 1e6 Pa; 2D: 200 N/m, 1 MPa on 0.2 mm grains)")
      ->excludes(in);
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
