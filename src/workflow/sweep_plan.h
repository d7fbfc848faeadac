// The plan of `granpack sweep` (prepare over pressures x seeds x dims x
// friction): the request as the command line writes it, validated once;
// the runs, their command lines, what each run's folder says when it ends,
// and the settings the tables record. Where the runs execute is the
// command's (cli/executor_jobs.h); the tables are workflow/sweep_table.h's.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "workflow/sweep_table.h"

namespace granpack {

// Lists as comma-separated text, as given (validated by plan_sweep).
struct SweepRequest {
  std::string pressures, dims = "3", friction = "off", alpha = "0,1", relaxer = "fire", protocol = "servo", config;
  std::string pressures_2d;  // the 2D runs' pressures [N/m]; empty: `pressures`
  long long seeds = 3, N = 500, jobs = 0;  // jobs 0: the available cores
  long long max_steps = 0;                  // 0: prepare's default budget
  std::string executor = "local";           // where the runs go (recorded for --resume)
};
// A key per member; a key missing from a sweep_options.json takes the
// request's default (sweeps from before --executor ran locally).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SweepRequest, pressures, pressures_2d, dims, friction, alpha, relaxer, protocol,
                                                config, seeds, N, jobs, max_steps, executor)

// DIR/sweep_options.json: what `sweep --resume DIR` continues with (the
// config file by its absolute path).
nlohmann::json sweep_request_json(SweepRequest r);
SweepRequest sweep_request_from(const std::string& dir);  // InputError naming the file

// The validated plan: every list parsed, nothing started.
struct SweepPlan {
  std::vector<double> pressures, pressures_2d, alphas;  // pressures_2d: of the 2D runs
  std::vector<int> dims;
  std::vector<bool> friction;
  std::vector<SweepRun> runs;  // name, dim, frictional, p_target, seed
  const std::vector<double>& of_dim(int dim) const { return dim == 2 ? pressures_2d : pressures; }
  std::size_t jobs = 1;
};

// A pressure in folder names (sweep runs, reproduce's sound packings), one
// form for all: "1e04", "2.5e05", "2e01", "5e-01" (six significant digits
// at most).
std::string pressure_label(double p);

// Every list parsed and every run named; InputError naming the option,
// also for a pressure beyond the model in its dimension
// (workflow/prepare_job.h require_within_model). `cores`: the runs at a time
// when the request says 0.
SweepPlan plan_sweep(const SweepRequest& request, std::size_t cores);

// The `granpack prepare` command line of a run writing into `dir`.
std::vector<std::string> prepare_arguments(const SweepRequest& request, const SweepRun& run, const std::filesystem::path& dir);

// The last line of a run's output that says what went wrong.
std::string run_error_message(const std::filesystem::path& log);

// How a run's process ended.
struct RunEnd {
  int exit_code = 0;     // -signal when it was killed
  bool started = false;  // false: it could not be started
  double wall_s = 0.0;
};

// Fills the measured fields of `run` from its folder's summary.json and how it ended.
void read_run(SweepRun& run, const std::filesystem::path& dir, const RunEnd& end);

// The "settings" of sweep.json and summary.json.
nlohmann::json sweep_settings_json(const SweepRequest& request, const SweepPlan& plan);

}  // namespace granpack
