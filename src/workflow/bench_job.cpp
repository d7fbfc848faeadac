#include "workflow/bench_job.h"

#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

#include "core/error.h"
#include "core/memory_estimate.h"
#include "core/tiling.h"
#include "dynamics/parallel.h"
#include "dynamics/step_monitor.h"
#include "dynamics/time_step.h"
#include "io/lammps_data.h"
#include "io/packing_input.h"
#include "protocol/compression.h"
#include "workflow/model_system.h"
#include "workflow/option_names.h"
#include "workflow/packing_input.h"
#include "workflow/thread_options.h"

namespace granpack {

namespace {

// The dimension of the generated packing (3 unless asked).
int generated_dim(const BenchRequest& o) { return o.dim.value_or(3); }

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
std::size_t generated_base(const BenchRequest& o) {
  return static_cast<std::size_t>(std::llround(static_cast<double>(o.N) / std::pow(tiles_per_edge(o.N, generated_dim(o)), generated_dim(o))));
}

System compressed_bench_packing(const BenchRequest& o, double pressure, const io::Model& model, std::size_t n, double& dt) {
  System system = make_gas_system(model, n, generated_dim(o), generated_dim(o) == 3 ? 0.3 : 0.5, o.seed, ContactLaw::frictionless(model.material));
  dt = model_time_step(model, system);
  // A quick, loose preparation: the benchmark only needs a dense, loaded
  // contact network (`granpack prepare` makes equilibrium packings).
  CompressionSettings c;
  c.target_pressure = pressure;
  c.time_step = dt;
  c.max_strain_per_step = 2e-5;
  c.damping.translational = c.damping.rotational = 0.01 / dt;
  c.pressure_tolerance = 0.05;
  c.force_tolerance = 0.05;
  c.max_steps = 100000;
  const CompressionResult r = compress_to_pressure(system, c);
  if (r.pressure < 0.5 * pressure)
    throw PhysicsError(fmt::format("bench packing reached only p = {:.4g} of {} in {} steps", r.pressure, pressure, r.steps));
  ContactLaw frictional = model.law;  // Hertz-Mindlin, unless --tangential off asks for none
  if (!frictional.has_tangential() && !o.overrides.tangential) frictional.tangential = TangentialLaw::Mindlin;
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
System build_bench_packing(const BenchRequest& o, double pressure, const io::Model& model, double& dt,
                           std::optional<PackingMeasures>& tile_measures) {
  const int k = tiles_per_edge(o.N, generated_dim(o));
  System base = compressed_bench_packing(o, pressure, model, generated_base(o), dt);
  if (k == 1) return base;
  prime_forces(base);
  tile_measures = measure_packing(base);
  TiledPacking tiled = tile_packing(base.cell(), base.particles(), {k, k, generated_dim(o) == 3 ? k : 1});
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

// Advances `system` (a copy of the start state) by `steps` undamped steps.
// With the blow-up detection the commands run with (dynamics/step_monitor.h).
BenchTiming time_run(System& system, double dt, std::uint64_t steps, const std::string& threads) {
  apply_thread_policy(parse_thread_policy(threads, option("threads")));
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

std::string generated_source(const BenchRequest& o, double pressure, std::size_t n) {
  const std::string made = fmt::format("generated: N={} p={} seed={}", generated_base(o), pressure, o.seed);
  if (n == generated_base(o)) return made;
  const int k = tiles_per_edge(o.N, generated_dim(o));
  return fmt::format("{}, tiled {} x {}{} to N = {}", made, k, k, generated_dim(o) == 3 ? fmt::format(" x {}", k) : "", n);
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
// `keep_dir`, packing.data); the System is gone when this returns.
BenchStart write_start(const BenchRequest& o, double pressure, const std::filesystem::path& file,
                       const std::optional<std::filesystem::path>& keep_dir) {
  double dt = 0.0;
  std::optional<InputPacking> loaded;
  const io::Model model = read_model(o.config, o.overrides);
  if (!o.in.empty()) {
    loaded.emplace(read_packing_input(o.in, o.dim, o.config, o.overrides));
    dt = loaded->state.record.time_step > 0.0 ? loaded->state.record.time_step : model_time_step(model, loaded->state.system);
  }
  std::optional<PackingMeasures> tile_measures;
  System start = loaded ? std::move(loaded->state.system) : build_bench_packing(o, pressure, model, dt, tile_measures);
  loaded.reset();
  prime_forces(start);
  io::RunRecord record;
  record.material = model.material;
  record.time_step = dt;
  record.protocol = nlohmann::json{{"name", "bench"}, {"pressure", pressure}, {"seed", o.seed}}.dump();
  io::write_state_file(file, start, record);
  if (keep_dir) io::write_lammps_data(*keep_dir / "packing.data", start.cell(), start.particles());
  return {start.size(), start.dim(), start.law().describe(), tile_measures ? *tile_measures : measure_packing(start), dt};
}

}  // namespace

double default_bench_pressure(int dim) { return dim == 3 ? 1e6 : 200.0; }

BenchResult run_bench(const BenchRequest& o, const std::optional<std::filesystem::path>& keep_dir) {
  const double pressure = o.p.value_or(default_bench_pressure(generated_dim(o)));
  const io::Model model = read_model(o.config, o.overrides);
  model.config.finish();
  if (o.steps == 0) throw InputError(option_value("steps", 0) + ": need at least one step");
  for (const std::string& t : o.threads) parse_thread_policy(t, option("threads"));
  const bool from_file = !o.in.empty();
  if (!from_file) {
    if (o.N < 2) throw InputError(fmt::format("{}: need at least 2 grains", option_value("N", o.N)));
    if (!(pressure > 0.0)) throw InputError(fmt::format("{}: must be > 0 [Pa; N/m in 2D]", option_value("p", pressure)));
    require_memory(option_value("N", o.N), system_memory(static_cast<double>(o.N), generated_dim(o), model.dynamics.skin_fraction));
  }
  // Only one System is held while timing (a million grains in 1 GiB): the
  // start is written to a state file and read back for each thread count.
  if (keep_dir) std::filesystem::create_directories(*keep_dir);
  const ScratchDir scratch;
  const std::filesystem::path start_file = keep_dir ? *keep_dir / "packing.h5" : scratch.path / "start.h5";
  const BenchStart start = write_start(o, pressure, start_file, keep_dir);

  BenchResult result;
  result.N = start.n;
  result.dim = start.dim;
  result.law = start.law;
  result.measures = start.measures;
  result.time_step = start.dt;
  result.tiled = !from_file && start.n != generated_base(o);
  result.source = from_file ? o.in : generated_source(o, pressure, start.n);
  std::optional<std::uint64_t> first_digest;
  std::optional<CompetingLoad> load;
  if (o.competing_load) load.emplace();
  for (const std::string& t : o.threads) {
    System run = io::load_packing(start_file, {model.material, model.law, model.dynamics.skin_fraction, std::nullopt, {}}).system;  // its law is the run's
    result.timings.push_back(time_run(run, start.dt, o.steps, t));
    const std::uint64_t digest = state_digest(run);
    if (!first_digest) first_digest = digest;
    result.identical = result.identical && digest == *first_digest;
  }

  nlohmann::json runs = nlohmann::json::array();
  const double first = result.timings.front().particle_steps_per_s;
  for (const BenchTiming& t : result.timings)
    runs.push_back({{"threads", t.threads}, {"wall_s", t.wall_s}, {"particle_steps_per_s", t.particle_steps_per_s},
                    {"over_first", t.particle_steps_per_s / first}, {"neighbor_builds", t.neighbor_builds},
                    {"threads_at_end", t.threads_at_end}});
  const PackingMeasures& m = start.measures;
  result.summary = {
      {"particle_steps_per_s", first},
      {"threads", result.timings.front().threads},
      {"runs", runs},
      {"competing_load", o.competing_load},
      {"identical_across_threads", result.identical},
      {"N", start.n}, {"dim", start.dim}, {"steps", o.steps}, {"time_step_s", start.dt},
      {"p", m.pressure}, {"phi", m.packing_fraction}, {"Z", m.coordination.Z},
      {"contact_law", start.law},
      {"source", result.source},
  };
  return result;
}

}  // namespace granpack
