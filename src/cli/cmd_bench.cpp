// granpack bench: particle-steps per second of the damped Hertz–Mindlin
// dynamics, per thread count (docs/performance.md; the work:
// workflow/bench_job.h). --N builds the benchmark packing, --in times a
// given one. --out keeps the start state as packing.h5 and packing.data,
// which bench/peers/lammps feeds to LAMMPS.
#include <fmt/format.h>

#include <optional>

#include "cli/commands.h"
#include "cli/parse_errors.h"
#include "cli/model_options.h"
#include "cli/run_output.h"
#include "core/error.h"
#include "workflow/bench_job.h"

namespace granpack::cli {

namespace {

struct BenchOptions {
  std::string out;
  BenchRequest request;
  double pressure = 0.0;  // --p, when given
  bool json = false;
  ModelOptions model;
};

void print_bench(const BenchRequest& r, const BenchResult& b) {
  const PackingMeasures& m = b.measures;
  fmt::print("bench: N = {}, {} steps, p = {:.4g} {}, phi = {:.4f}, Z = {:.3f}, {}\n", b.N, r.steps, m.pressure,
             b.dim == 3 ? "Pa" : "N/m", m.packing_fraction, m.coordination.Z, b.law);
  if (b.tiled) fmt::print("  {}\n", b.source);
  if (r.competing_load) fmt::print("  with one competing CPU-bound process\n");
  const double first = b.timings.front().particle_steps_per_s;
  for (const BenchTiming& t : b.timings)
    fmt::print("  threads {:>4}: {:.3e} particle-steps/s, {:.2f}x the first ({:.2f} s, {} neighbour builds{})\n", t.threads,
               t.particle_steps_per_s, t.particle_steps_per_s / first, t.wall_s, t.neighbor_builds,
               t.threads == "auto" ? fmt::format(", ending on {}", t.threads_at_end) : "");
  fmt::print("  final states {} across thread counts\n", b.identical ? "bitwise identical" : "DIFFER");
}

void run_bench(BenchOptions o, const CLI::App& cmd) {
  if (cmd.count("--p") > 0) o.request.p = o.pressure;
  if (cmd.count("--threads") == 0 && global_threads()) o.request.threads = {*global_threads()};
  o.request.config = o.model.config_path;
  o.request.overrides = o.model.overrides();
  std::optional<RunOutput> out;
  if (!o.out.empty()) out.emplace(o.out, "bench");
  const BenchResult b = run_bench(o.request, out ? std::optional(out->dir()) : std::nullopt);
  if (out) out->write_summary(b.summary);
  if (o.json) {
    fmt::print("{}\n", b.summary.dump());
    return;
  }
  print_bench(o.request, b);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  BenchRequest& r = options->request;
  auto* cmd = app.add_subcommand("bench", "Particle-steps per second of the Hertz-Mindlin dynamics, per thread count");
  auto* in = cmd->add_option("--in", r.in, "time this packing (packing.h5 or LAMMPS dump) instead of building one");
  cmd->add_option("--N", r.N, "grains of the generated packing (above 20000: a compressed one tiled k x k x k)")
      ->transform(whole_number())
      ->excludes(in);
  cmd->add_option("--p", options->pressure,
                  "pressure of the generated packing [Pa; N/m in 2D] (default 1e6 Pa; 2D: 200 N/m, 1 MPa on 0.2 mm grains)")
      ->excludes(in);
  cmd->add_option("--seed", r.seed, "seed of the generated packing")->excludes(in);
  cmd->add_option("--dim", r.dim, "2 or 3")->check(CLI::IsMember({2, 3}));
  cmd->add_option("--steps", r.steps, "timed steps per thread count")->transform(whole_number())->capture_default_str();
  cmd->add_option("--threads", r.threads,
                  "thread counts to time, each a count or auto (default 1,2,auto; after `granpack --threads T`, T alone)")
      ->delimiter(',');
  cmd->add_flag("--competing-load", r.competing_load, "time with one other CPU-bound process running (a spinning child process)");
  cmd->add_flag("--json", options->json, "print one JSON object {\"particle_steps_per_s\": ...} on stdout");
  cmd->add_option("--out", options->out, "also write packing.h5, packing.data (for bench/peers/lammps), summary.json");
  options->model.add_to(*cmd);
  cmd->callback([options, cmd] { run_bench(*options, *cmd); });
}

}  // namespace granpack::cli
