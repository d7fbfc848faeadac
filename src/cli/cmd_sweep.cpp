// granpack sweep: `granpack prepare` over pressures x seeds (x dims, x
// friction), the runs in parallel as separate processes of this binary
// (K at a time, OMP_NUM_THREADS=1 each), then the table of means and
// standard errors over seeds and the fits Z(p), phi(p) of the paper's
// Eqs. (29), (30)
// (protocol/sweep_table.h). Writes DIR/runs/<name>/ (each prepare's own
// output, with output.log), DIR/runs.csv, DIR/sweep.csv, DIR/sweep.json,
// DIR/summary.json and DIR/log.jsonl.
// A run that exits 1 (no equilibrium) is recorded as not converged and left
// out of the means; one that exits 2 (input prepare rejects) stops the sweep
// with its message, exit 2, and removes DIR if the sweep created it.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "cli/checkpointer.h"
#include "cli/commands.h"
#include "cli/executor_jobs.h"
#include "cli/model_options.h"
#include "cli/process_pool.h"
#include "cli/run_output.h"
#include "cli/sweep_output.h"
#include "core/error.h"
#include "core/memory_estimate.h"
#include "io/atomic_write.h"
#include "protocol/sweep_table.h"

namespace granpack::cli {

namespace {

struct SweepOptions {
  std::string out, pressures, dims = "3", friction = "off", alpha = "0,1", relaxer = "fire", protocol = "servo", config;
  long long seeds = 3, n = 500, jobs = 0;  // jobs 0: the available cores
  long long max_steps = 0;                  // 0: prepare's default budget
  std::string resume;                       // --resume DIR
  std::string executor = "local";           // cli/executor_jobs.h
};

// DIR/sweep_options.json: what `sweep --resume DIR` continues with.
nlohmann::json options_json(const SweepOptions& o) {
  return {{"pressures", o.pressures}, {"dims", o.dims}, {"friction", o.friction}, {"alpha", o.alpha}, {"relaxer", o.relaxer},
          {"protocol", o.protocol}, {"config", o.config.empty() ? "" : std::filesystem::absolute(o.config).string()},
          {"seeds", o.seeds}, {"N", o.n}, {"jobs", o.jobs}, {"max_steps", o.max_steps},
          // A resumed sweep goes back to the same Dask scheduler; pipes are this run's own.
          {"executor", parse_executor(o.executor).kind == Executor::Kind::Pipe ? "local" : o.executor}};
}

SweepOptions resumed_options(const std::string& dir) {
  const std::filesystem::path file = std::filesystem::path(dir) / "sweep_options.json";
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("--resume {}: {} missing: not a sweep directory", dir, file.string()));
  SweepOptions o;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    o.pressures = j.at("pressures");
    o.dims = j.at("dims");
    o.friction = j.at("friction");
    o.alpha = j.at("alpha");
    o.relaxer = j.at("relaxer");
    o.protocol = j.at("protocol");
    o.config = j.at("config");
    o.seeds = j.at("seeds");
    o.n = j.at("N");
    o.jobs = j.at("jobs");
    o.max_steps = j.at("max_steps");
    o.executor = j.value("executor", "local");
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: malformed ({})", file.string(), e.what()));
  }
  o.out = dir;
  o.resume = dir;
  return o;
}

// The validated plan: every list parsed, nothing started.
struct SweepPlan {
  std::vector<double> pressures, alphas;
  std::vector<int> dims;
  std::vector<bool> friction;
  std::vector<SweepRun> runs;  // name, dim, frictional, p_target, seed
  std::size_t jobs = 1;
  Executor executor;
};

std::vector<std::string> split_list(const std::string& key, const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) throw InputError(fmt::format("{} '{}': an empty item in the comma-separated list", key, text));
    items.push_back(item);
  }
  if (items.empty() || text.back() == ',')
    throw InputError(fmt::format("{} '{}': need a non-empty comma-separated list", key, text));
  std::set<std::string> seen;
  for (const auto& item : items)
    if (!seen.insert(item).second) throw InputError(fmt::format("{} '{}': '{}' appears twice", key, text, item));
  return items;
}

double parse_number(const std::string& key, const std::string& item) {
  char* end = nullptr;
  const double v = std::strtod(item.c_str(), &end);
  if (end == item.c_str() || *end != '\0' || !std::isfinite(v))
    throw InputError(fmt::format("{}: '{}' is not a number", key, item));
  return v;
}

// "1e+06" -> "1e06": names of run folders.
std::string pressure_label(double p) {
  std::string s = fmt::format("{:g}", p);
  s.erase(std::remove(s.begin(), s.end(), '+'), s.end());
  return s;
}

SweepPlan plan_sweep(const SweepOptions& o) {
  SweepPlan plan;
  if (o.pressures.empty()) throw InputError("--pressures: need a non-empty comma-separated list of target pressures > 0");
  for (const auto& item : split_list("--pressures", o.pressures)) {
    const double p = parse_number("--pressures", item);
    if (!(p > 0.0)) throw InputError(fmt::format("--pressures: {}: every target pressure must be > 0 [Pa] (2D: [N/m])", item));
    plan.pressures.push_back(p);
  }
  for (const auto& item : split_list("--alpha", o.alpha)) {
    const double a = parse_number("--alpha", item);
    if (!(a >= 0.0 && a <= 1.0)) throw InputError(fmt::format("--alpha: {}: must lie in [0, 1]", item));
    plan.alphas.push_back(a);
  }
  for (const auto& item : split_list("--dims", o.dims)) {
    if (item != "2" && item != "3") throw InputError(fmt::format("--dims: '{}': allowed are 2 and 3", item));
    plan.dims.push_back(item == "2" ? 2 : 3);
  }
  for (const auto& item : split_list("--friction", o.friction)) {
    if (item != "off" && item != "on") throw InputError(fmt::format("--friction: '{}': allowed are off and on", item));
    plan.friction.push_back(item == "on");
  }
  if (o.seeds < 1) throw InputError(fmt::format("--seeds {}: need at least 1 seed", o.seeds));
  if (o.n < 1) throw InputError(fmt::format("--N {}: need at least one grain", o.n));
  if (o.max_steps < 0) throw InputError(fmt::format("--max-steps {}: must be >= 1 (or 0: prepare's default)", o.max_steps));
  if (o.jobs < 0) throw InputError(fmt::format("--jobs {}: must be >= 1 (or 0: one per available core)", o.jobs));
  plan.executor = parse_executor(o.executor);
  if (!o.config.empty()) {  // the same checks as prepare's, before anything runs
    ModelOptions m;
    m.config_path = o.config;
    build_model(m).config.finish();
  }
  if (std::filesystem::exists(o.out) && !std::filesystem::is_directory(o.out))
    throw InputError(fmt::format("--out {}: exists and is not a directory", o.out));
  std::set<std::string> names;
  for (int dim : plan.dims)
    for (bool frictional : plan.friction)
      for (double p : plan.pressures)
        for (long long seed = 1; seed <= o.seeds; ++seed) {
          SweepRun r;
          r.dim = dim;
          r.frictional = frictional;
          r.p_target = p;
          r.seed = static_cast<std::uint64_t>(seed);
          r.name = fmt::format("{}d_{}_p{}_s{}", dim, frictional ? "on" : "off", pressure_label(p), seed);
          if (!names.insert(r.name).second)
            throw InputError(fmt::format("--pressures: {} is too close to another pressure (same run name {}); they must "
                                         "differ in the first 6 digits",
                                         p, r.name));
          plan.runs.push_back(r);
        }
  plan.jobs = o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : available_cores();
  const double at_once = static_cast<double>(std::min(plan.jobs, plan.runs.size()));
  require_memory(fmt::format("--N {} with {} prepare runs at once", o.n, at_once),
                 at_once * system_memory(static_cast<double>(o.n), 3));
  return plan;
}

std::vector<std::string> prepare_arguments(const SweepOptions& o, const SweepRun& r, const std::filesystem::path& dir) {
  std::vector<std::string> a{"prepare", "--N", std::to_string(o.n), "--dim", std::to_string(r.dim),
                             "--p", fmt::format("{:.17g}", r.p_target), "--protocol", o.protocol,
                             "--friction", r.frictional ? "on" : "off", "--relaxer", o.relaxer,
                             "--seed", std::to_string(r.seed), "--out", dir.string()};
  if (!o.config.empty()) a.insert(a.end(), {"--config", std::filesystem::absolute(o.config).string()});
  if (o.max_steps > 0) a.insert(a.end(), {"--max-steps", std::to_string(o.max_steps)});
  return a;
}

// The last lines of a run's output that say what went wrong.
std::string error_message(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, found, last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error") != std::string::npos || line.find("failure") != std::string::npos) found = line;
  }
  std::string message = found.empty() ? last : found;
  for (const char* prefix : {"granpack: error: ", "granpack: physics failure: "})
    if (message.rfind(prefix, 0) == 0) message.erase(0, std::strlen(prefix));
  return message;
}

// Fills the measured fields of `r` from the run's summary.json and its exit code.
void read_run(SweepRun& r, const std::filesystem::path& dir, const JobOutcome& outcome) {
  r.exit_code = outcome.exit_code;
  const std::filesystem::path summary = dir / "summary.json";
  if (std::filesystem::exists(summary)) {
    try {
      std::ifstream in(summary);
      const nlohmann::json j = nlohmann::json::parse(in);
      r.p = j.at("p");
      r.phi = j.at("phi");
      r.Z = j.at("Z");
      r.Z_nonrattler = j.at("Z_nonrattler");
      r.rattler_fraction = j.at("rattler_fraction");
      r.unbalanced_force_ratio = j.at("unbalanced_force_ratio");
      r.steps = j.at("steps");
      r.wall_s = j.at("wall_s");
      r.converged = j.at("converged");
      r.measured = true;
    } catch (const std::exception& e) {
      r.note = fmt::format("unreadable summary.json: {}", e.what());
    }
  }
  if (outcome.exit_code != 0) {
    r.converged = false;
    const std::string why = error_message(dir / "output.log");
    if (!outcome.started)
      r.note = "could not start the prepare process";
    else if (outcome.exit_code < 0)
      r.note = fmt::format("killed by signal {}", -outcome.exit_code);
    else
      r.note = fmt::format("exit {}: {}", outcome.exit_code, why);
  } else if (!r.measured && r.note.empty()) {
    r.note = "exit 0 but no summary.json";
  } else if (!r.converged && r.note.empty()) {
    r.note = "summary.json says not converged";
  }
  if (!r.note.empty()) r.note += " (excluded from the means)";
  if (!r.measured) r.wall_s = outcome.wall_s;
}

nlohmann::json settings_json(const SweepOptions& o, const SweepPlan& plan) {
  nlohmann::json friction = nlohmann::json::array();
  for (bool f : plan.friction) friction.push_back(f ? "on" : "off");
  return {{"pressures", plan.pressures}, {"seeds", o.seeds},   {"dims", plan.dims},
          {"friction", friction},         {"N", o.n},           {"relaxer", o.relaxer},
          {"protocol", o.protocol},       {"jobs", plan.jobs},  {"config", o.config},
          {"max_steps", o.max_steps},
          {"alpha", plan.alphas},
          {"alpha_note", "recorded only: the elastic moduli at these alpha are computed later (granpack moduli)"},
          {"seed_values", fmt::format("1..{}", o.seeds)}};
}

void run_sweep(const SweepOptions& o) {
  const SweepPlan plan = plan_sweep(o);
  const std::filesystem::path root(o.out);
  const bool existed = std::filesystem::exists(root);
  std::vector<SweepRun> runs = plan.runs;
  std::vector<Job> jobs;
  std::vector<std::size_t> run_of_job;
  std::size_t finished = 0;
  const bool resuming = !o.resume.empty();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::filesystem::path dir = root / "runs" / runs[k].name;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(fmt::format("--out {}: cannot create {} ({})", o.out, dir.string(), ec.message()));
    // --resume: a run with a summary and no checkpoint has ended (prepare
    // exits 1 with a summary when it does not converge); one with a
    // checkpoint continues from it; the others start again.
    const bool checkpointed = resuming && std::filesystem::exists(dir / "checkpoint" / "state.h5");
    if (resuming && !checkpointed && std::filesystem::exists(dir / "summary.json")) {
      JobOutcome done;
      done.index = k;
      done.started = true;
      read_run(runs[k], dir, done);
      if (!runs[k].converged) runs[k].exit_code = 1;
      ++finished;
      continue;
    }
    if (!checkpointed) {  // the files of an earlier sweep into the same DIR
      std::filesystem::remove(dir / "summary.json", ec);
      std::filesystem::remove(dir / "log.jsonl", ec);
      std::filesystem::remove_all(dir / "checkpoint", ec);
    }
    jobs.push_back({checkpointed ? std::vector<std::string>{"prepare", "--resume", dir.string()} : prepare_arguments(o, runs[k], dir),
                    dir / "output.log"});
    run_of_job.push_back(k);
  }
  if (!resuming) io::write_text_atomically(root / "sweep_options.json", options_json(o).dump(2) + "\n");
  RunOutput out(root, "sweep");
  out.log({{"event", "start"}, {"runs", runs.size()}, {"jobs", plan.jobs}});
  fmt::print("sweep: {} runs ({} finished before), {} -> {}\n", runs.size(), finished,
             plan.executor.kind == Executor::Kind::Local ? fmt::format("{} at a time", plan.jobs)
             : plan.executor.kind == Executor::Kind::Dask ? "on " + o.executor
                                                          : "on granpack.sweep's executor",
             o.out);
  std::fflush(stdout);

  const auto t0 = std::chrono::steady_clock::now();
  std::string rejected;
  const PoolSettings pool{current_executable(), {"OMP_NUM_THREADS=1"}, plan.jobs};
  try {
    run_jobs_on(plan.executor, jobs, pool, [&](const JobOutcome& outcome) {
      SweepRun& r = runs[run_of_job[outcome.index]];
      const std::filesystem::path dir = root / "runs" / r.name;
      if (outcome.exit_code == 2) {
        rejected = fmt::format("run {}: prepare rejected the input: {}", r.name, error_message(dir / "output.log"));
        return false;
      }
      read_run(r, dir, outcome);
      ++finished;
      out.log({{"event", "run"}, {"name", r.name}, {"exit_code", r.exit_code}, {"converged", r.converged}, {"p", r.p},
               {"phi", r.phi}, {"Z_nonrattler", r.Z_nonrattler}, {"wall_s", r.wall_s}, {"note", r.note}});
      fmt::print("sweep: [{}/{}] {}: {} p = {:.4g}, phi = {:.4f}, Z = {:.3f}, Z without rattlers = {:.3f} ({:.1f} s){}\n",
                 finished, runs.size(), r.name, r.converged ? "converged," : "NOT converged,", r.p, r.phi, r.Z,
                 r.Z_nonrattler, r.wall_s, r.note.empty() ? "" : " -- " + r.note);
      std::fflush(stdout);
      return true;
    });
  } catch (const InputError&) {  // an executor that cannot be used: nothing is left behind
    if (!existed) std::filesystem::remove_all(root);
    throw;
  }
  if (!rejected.empty()) {
    if (!existed) std::filesystem::remove_all(root);
    throw InputError(rejected);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::vector<SweepRow> rows = aggregate_runs(runs);
  const std::vector<SweepFits> fits = fit_sweep(rows);
  const nlohmann::json fits_j = fits_json(fits);
  const std::size_t converged = static_cast<std::size_t>(
      std::count_if(runs.begin(), runs.end(), [](const SweepRun& r) { return r.converged && r.measured; }));
  nlohmann::json notes = nlohmann::json::array();
  for (const SweepRun& r : runs)
    if (!r.note.empty()) notes.push_back(fmt::format("{}: {}", r.name, r.note));
  const nlohmann::json settings = settings_json(o, plan);

  io::write_text_atomically(out.file("runs.csv"), runs_csv(runs));
  io::write_text_atomically(out.file("sweep.csv"), sweep_csv(rows));
  const nlohmann::json sweep = {{"settings", settings}, {"rows", rows_json(rows)}, {"fits", fits_j},
                                {"runs", runs_json(runs)}, {"notes", notes},
                                {"statistics", "mean and standard error (s / sqrt(n)) over the converged seeds"}};
  io::write_text_atomically(out.file("sweep.json"), sweep.dump(2) + "\n");
  out.write_summary({{"settings", settings},
                     {"runs", runs.size()},
                     {"converged_runs", converged},
                     {"failed_runs", runs.size() - converged},
                     {"wall_s", wall},
                     {"executor", plan.executor.kind == Executor::Kind::Pipe ? "granpack.sweep" : o.executor},
                     {"fits", fits_j},
                     {"notes", notes},
                     {"files", {"sweep.csv", "sweep.json", "runs.csv", "runs/<name>/"}}});
  out.log({{"event", "end"}, {"converged_runs", converged}, {"wall_s", wall}});
  fmt::print("sweep: {} of {} runs converged ({:.1f} s) -> {}/sweep.csv\n", converged, runs.size(), wall, o.out);
  for (const SweepFits& f : fits)
    for (const auto& [label, c] : {std::pair{"Z_nonrattler = Z_c + (p/p0)^a", &f.Z_nonrattler},
                                   std::pair{"phi = phi_c + (p/p1)^b", &f.phi}}) {
      if (c->fitted)
        fmt::print("sweep: {}D friction {}: {}: offset {:.4g} +- {:.2g}, scale {:.3g} +- {:.2g}, exponent {:.3g} +- {:.2g}\n",
                   f.dim, f.frictional ? "on" : "off", label, c->fit.law.offset, c->fit.sigma_offset, c->fit.law.scale,
                   c->fit.sigma_scale, c->fit.law.exponent, c->fit.sigma_exponent);
      else
        fmt::print("sweep: {}D friction {}: {}: no fit ({})\n", f.dim, f.frictional ? "on" : "off", label, c->note);
    }
  if (converged == 0) throw PhysicsError("no run of the sweep reached equilibrium (see runs.csv and runs/<name>/output.log)");
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand("sweep", "granpack prepare over pressures x seeds (x dims, x friction), in parallel; "
                                          "table of means and standard errors, fits Z(p) and phi(p) (the paper's Eqs. (29), (30))");
  cmd->add_option("--out", o->out, "output directory (sweep.csv, sweep.json, runs.csv, summary.json, runs/)");
  cmd->add_option("--pressures", o->pressures, "target pressures, comma-separated, e.g. 1e4,1e5,1e6 [Pa] (2D: [N/m])");
  cmd->add_option("--resume", o->resume,
                  "continue the stopped sweep in this directory: finished runs are kept, checkpointed ones resumed "
                  "(prepare --resume), the others run again; takes no other option");
  cmd->add_option("--seeds", o->seeds, "seeds per pressure (seed values 1..S)");
  cmd->add_option("--dims", o->dims, "dimensions, comma-separated: 2 and/or 3");
  cmd->add_option("--friction", o->friction, "friction during preparation, comma-separated: off and/or on");
  cmd->add_option("--alpha", o->alpha, "tangential stiffness scales for the moduli (recorded only; moduli come later)");
  cmd->add_option("--N", o->n, "grains per packing");
  cmd->add_option("--relaxer", o->relaxer, "fire (default: enthalpy minimisation, docs/preparation.md) or damped")->check(CLI::IsMember({"damped", "fire"}));
  cmd->add_option("--protocol", o->protocol, "servo or relax (see granpack prepare)")->check(CLI::IsMember({"servo", "relax"}));
  cmd->add_option("--jobs", o->jobs, "runs at a time (default: the available cores), each with OMP_NUM_THREADS=1");
  cmd->add_option("--config", o->config, "TOML model file passed to every prepare run");
  cmd->add_option("--max-steps", o->max_steps, "step budget of each prepare run (default: prepare's)");
  cmd->add_option("--executor", o->executor,
                  "where the runs go: local (processes here, the default) or dask://HOST:PORT (a Dask scheduler; on MPI: "
                  "mpirun -n K /usr/bin/python3 -m mpi4py.futures -m granpack.sweep ..., docs/python.md); with --resume: "
                  "instead of the stored one");
  cmd->callback([o, cmd] {
    if (!o->resume.empty()) {
      const std::string executor = o->executor;
      const bool other_executor = cmd->get_option("--executor")->count() > 0;
      if (other_executor) cmd->get_option("--executor")->clear();
      RobustnessOptions::refuse_other_options(*cmd);
      SweepOptions resumed = resumed_options(o->resume);
      if (other_executor) resumed.executor = executor;
      run_sweep(resumed);
    } else if (o->out.empty()) {
      throw InputError("--out DIR is required (or --resume DIR to continue a stopped sweep)");
    } else {
      run_sweep(*o);
    }
  });
}

}  // namespace granpack::cli
