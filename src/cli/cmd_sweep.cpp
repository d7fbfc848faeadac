// granpack sweep: `granpack prepare` over pressures x seeds (x dims, x
// friction) (the plan: workflow/sweep_plan.h), the runs in parallel as
// separate processes of this binary (K at a time, OMP_NUM_THREADS=1 each)
// or on a Dask or MPI executor (cli/executor_jobs.h), then the table of
// means and standard errors over seeds and the fits Z(p), phi(p) of the
// paper's Eqs. (29), (30) (workflow/sweep_table.h). Writes
// DIR/runs/<name>/ (each prepare's own output, with output.log),
// DIR/runs.csv, DIR/sweep.csv, DIR/sweep.json, DIR/summary.json and
// DIR/log.jsonl. A run that exits 1 (no equilibrium) is recorded as not
// converged and left out of the means; one that exits 2 (input prepare
// rejects) stops the sweep with its message, exit 2, and removes DIR if the
// sweep created it.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>

#include "cli/checkpointer.h"
#include "cli/commands.h"
#include "cli/parse_errors.h"
#include "cli/executor_jobs.h"
#include "cli/run_output.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "workflow/sweep_files.h"
#include "workflow/sweep_plan.h"

namespace granpack::cli {

namespace {

struct SweepOptions {
  std::string out, resume;  // --resume DIR
  SweepRequest request;     // request.executor: cli/executor_jobs.h
};

// DIR/sweep_options.json, with the executor a resumed sweep goes back to
// (the same Dask scheduler; pipes are this run's own).
nlohmann::json options_json(const SweepOptions& o) {
  SweepRequest stored = o.request;
  if (parse_executor(stored.executor).kind == Executor::Kind::Pipe) stored.executor = "local";
  return sweep_request_json(stored);
}

// The runs of the plan with what is left to do: a job per run that has
// not ended, and the runs that ended before (--resume) read back.
struct PendingRuns {
  std::vector<SweepRun> runs;
  std::vector<Job> jobs;
  std::vector<std::size_t> run_of_job;
  std::size_t finished = 0;
};

PendingRuns pending_runs(const SweepOptions& o, const SweepPlan& plan) {
  const std::filesystem::path root(o.out);
  const bool resuming = !o.resume.empty();
  PendingRuns p{plan.runs, {}, {}, 0};
  for (std::size_t k = 0; k < p.runs.size(); ++k) {
    const std::filesystem::path dir = root / "runs" / p.runs[k].name;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError(fmt::format("--out {}: cannot create {} ({})", o.out, dir.string(), ec.message()));
    // --resume: a run with a summary and no checkpoint has ended (prepare
    // exits 1 with a summary when it does not converge); one with a
    // checkpoint continues from it; the others start again.
    const bool checkpointed = resuming && std::filesystem::exists(dir / "checkpoint" / "state.h5");
    if (resuming && !checkpointed && std::filesystem::exists(dir / "summary.json")) {
      read_run(p.runs[k], dir, RunEnd{0, true, 0.0});
      if (!p.runs[k].converged) p.runs[k].exit_code = 1;
      ++p.finished;
      continue;
    }
    if (!checkpointed) {  // the files of an earlier sweep into the same DIR
      std::filesystem::remove(dir / "summary.json", ec);
      std::filesystem::remove(dir / "log.jsonl", ec);
      std::filesystem::remove_all(dir / "checkpoint", ec);
    }
    p.jobs.push_back({checkpointed ? std::vector<std::string>{"prepare", "--resume", dir.string()}
                                   : prepare_arguments(o.request, p.runs[k], dir),
                      dir / "output.log"});
    p.run_of_job.push_back(k);
  }
  return p;
}

void print_fits(const std::vector<SweepFits>& fits) {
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
}

struct SweepTables {
  std::size_t converged = 0;
  std::vector<SweepFits> fits;
};

// runs.csv, sweep.csv, sweep.json and summary.json.
SweepTables write_tables(const std::vector<SweepRun>& runs, const nlohmann::json& settings, const nlohmann::json& head,
                         RunOutput& out) {
  const std::vector<SweepRow> rows = aggregate_runs(runs);
  const std::vector<SweepFits> fits = fit_sweep(rows);
  const nlohmann::json fits_j = fits_json(fits);
  const std::size_t converged = static_cast<std::size_t>(
      std::count_if(runs.begin(), runs.end(), [](const SweepRun& r) { return r.converged && r.measured; }));
  nlohmann::json notes = nlohmann::json::array();
  for (const SweepRun& r : runs)
    if (!r.note.empty()) notes.push_back(fmt::format("{}: {}", r.name, r.note));
  io::write_text_atomically(out.file("runs.csv"), runs_csv(runs));
  io::write_text_atomically(out.file("sweep.csv"), sweep_csv(rows));
  const nlohmann::json sweep = {{"settings", settings}, {"rows", rows_json(rows)}, {"fits", fits_j},
                                {"runs", runs_json(runs)}, {"notes", notes},
                                {"statistics", "mean and standard error (s / sqrt(n)) over the converged seeds"}};
  io::write_text_atomically(out.file("sweep.json"), sweep.dump(2) + "\n");
  nlohmann::json summary = head;
  summary.update({{"settings", settings},
                  {"runs", runs.size()},
                  {"converged_runs", converged},
                  {"failed_runs", runs.size() - converged},
                  {"fits", fits_j},
                  {"notes", notes},
                  {"files", {"sweep.csv", "sweep.json", "runs.csv", "runs/<name>/"}}});
  out.write_summary(summary);
  return {converged, fits};
}

void run_sweep(const SweepOptions& o) {
  const SweepRequest& request = o.request;
  const Executor executor = parse_executor(request.executor);
  const SweepPlan plan = plan_sweep(request, available_cores());
  const std::filesystem::path root(o.out);
  const bool existed = std::filesystem::exists(root);
  RunOutput out(root, "sweep", o.resume.empty() ? LogStart::Fresh : LogStart::Continued);
  PendingRuns pending = pending_runs(o, plan);
  std::vector<SweepRun>& runs = pending.runs;
  if (o.resume.empty()) io::write_text_atomically(root / "sweep_options.json", options_json(o).dump(2) + "\n");
  out.log({{"event", "start"}, {"runs", runs.size()}, {"jobs", plan.jobs}});
  const std::string where = executor.kind == Executor::Kind::Local  ? fmt::format("{} at a time", plan.jobs)
                            : executor.kind == Executor::Kind::Dask ? "on " + request.executor
                                                                    : "on granpack.sweep's executor";
  fmt::print("sweep: {} runs ({} finished before), {} -> {}\n", runs.size(), pending.finished, where, o.out);
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  std::string rejected;
  const PoolSettings pool{current_executable(), {"OMP_NUM_THREADS=1"}, plan.jobs};
  try {
    run_jobs_on(executor, pending.jobs, pool, [&](const JobOutcome& outcome) {
      SweepRun& r = runs[pending.run_of_job[outcome.index]];
      const std::filesystem::path dir = root / "runs" / r.name;
      if (outcome.exit_code == 2) {
        rejected = fmt::format("run {}: prepare rejected the input: {}", r.name, run_error_message(dir / "output.log"));
        return false;
      }
      read_run(r, dir, RunEnd{outcome.exit_code, outcome.started, outcome.wall_s});
      out.log({{"event", "run"}, {"name", r.name}, {"exit_code", r.exit_code}, {"converged", r.converged}, {"p", r.p},
               {"phi", r.phi}, {"Z_nonrattler", r.Z_nonrattler}, {"wall_s", r.wall_s}, {"note", r.note}});
      fmt::print("sweep: [{}/{}] {}: {} p = {:.4g}, phi = {:.4f}, Z = {:.3f}, Z without rattlers = {:.3f} ({:.1f} s){}\n",
                 ++pending.finished, runs.size(), r.name, r.converged ? "converged," : "NOT converged,", r.p, r.phi, r.Z,
                 r.Z_nonrattler, r.wall_s, r.note.empty() ? "" : " -- " + r.note);
      std::fflush(stdout);
      return true;
    });
  } catch (const ExecutorLost& e) {  // the runs that finished stay
    throw ExecutorLost(fmt::format("{}; the {} runs that finished are kept: continue with granpack sweep --resume {}", e.what(),
                                   pending.finished, o.out));
  } catch (const InputError&) {  // an executor that cannot be used: nothing is left behind
    if (!existed) std::filesystem::remove_all(root);
    throw;
  }
  if (!rejected.empty()) {
    if (!existed) std::filesystem::remove_all(root);
    throw InputError(rejected);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const SweepTables tables = write_tables(
      runs, sweep_settings_json(request, plan),
      {{"wall_s", wall}, {"executor", executor.kind == Executor::Kind::Pipe ? "granpack.sweep" : request.executor}}, out);
  out.log({{"event", "end"}, {"converged_runs", tables.converged}, {"wall_s", wall}});
  fmt::print("sweep: {} of {} runs converged ({:.1f} s) -> {}/sweep.csv\n", tables.converged, runs.size(), wall, o.out);
  print_fits(tables.fits);
  if (tables.converged == 0) throw PhysicsError("no run of the sweep reached equilibrium (see runs.csv and runs/<name>/output.log)");
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = app.add_subcommand("sweep", "granpack prepare over pressures x seeds (x dims, x friction), in parallel; "
                                          "table of means and standard errors, fits Z(p) and phi(p) (the paper's Eqs. (29), (30))");
  cmd->add_option("--out", o->out, "output directory (sweep.csv, sweep.json, runs.csv, summary.json, runs/)");
  cmd->add_option("--pressures", o->request.pressures,
                  "target pressures, comma-separated, e.g. 1e4,1e5,1e6 [Pa] (2D, without --pressures-2d: [N/m])");
  cmd->add_option("--pressures-2d", o->request.pressures_2d,
                  "the 2D runs' target pressures [N/m], e.g. 2,20,200 (docs/preparation.md \"Pressures\"; default: --pressures)");
  cmd->add_option("--resume", o->resume,
                  "continue the stopped sweep in this directory: finished runs are kept, checkpointed ones resumed "
                  "(prepare --resume), the others run again; takes no other option but --executor");
  cmd->add_option("--seeds", o->request.seeds, "seeds per pressure (seed values 1..S)")
      ->transform(whole_number())
      ->capture_default_str();
  cmd->add_option("--dims", o->request.dims, "dimensions, comma-separated: 2 and/or 3");
  cmd->add_option("--friction", o->request.friction, "friction during preparation, comma-separated: off and/or on");
  cmd->add_option("--alpha", o->request.alpha, "tangential stiffness scales for the moduli (recorded only; moduli come later)");
  cmd->add_option("--N", o->request.N, "grains per packing")->transform(whole_number())->capture_default_str();
  cmd->add_option("--relaxer", o->request.relaxer, "fire (default: enthalpy minimisation, docs/preparation.md) or damped")->check(CLI::IsMember({"damped", "fire"}));
  cmd->add_option("--protocol", o->request.protocol, "servo or relax (see granpack prepare)")->check(CLI::IsMember({"servo", "relax"}));
  cmd->add_option("--jobs", o->request.jobs, "runs at a time (default: the available cores), each with OMP_NUM_THREADS=1")
      ->transform(whole_number())
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return std::stoll(text) >= 1 ? std::string() : text + ": must be >= 1 (leave it out for one run per core)";
          },
          "N >= 1"));
  cmd->add_option("--config", o->request.config, "TOML model file passed to every prepare run");
  cmd->add_option("--max-steps", o->request.max_steps, "step budget of each prepare run (default: prepare's)")
      ->transform(whole_number());
  cmd->add_option("--executor", o->request.executor,
                  "where the runs go: local (processes here, the default) or dask://HOST:PORT (a Dask scheduler; on MPI: "
                  "mpirun -n K /usr/bin/python3 -m mpi4py.futures -m granpack.sweep ..., docs/python.md); with --resume: "
                  "instead of the stored one");
  cmd->callback([o, cmd] {
    if (!o->resume.empty()) {
      const std::string executor = o->request.executor;
      const bool other_executor = cmd->get_option("--executor")->count() > 0;
      if (other_executor) cmd->get_option("--executor")->clear();
      RobustnessOptions::refuse_other_options(*cmd);
      SweepOptions resumed{o->resume, o->resume, sweep_request_from(o->resume)};
      if (other_executor) resumed.request.executor = executor;
      run_sweep(resumed);
    } else if (o->out.empty()) {
      throw InputError("--out DIR is required (or --resume DIR to continue a stopped sweep)");
    } else {
      run_sweep(*o);
    }
  });
}

}  // namespace granpack::cli
