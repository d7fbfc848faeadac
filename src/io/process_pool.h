// Runs independent jobs as child processes, at most `slots` at a time
// (posix_spawn + waitpid). Each child gets the parent's environment with
// the given overrides (e.g. OMP_NUM_THREADS=1) and writes its stdout and
// stderr into its own log file. Used by `granpack sweep` to run `granpack
// prepare` once per (pressure, seed, dim, friction). SIGINT or SIGTERM to
// the parent while jobs run: the children get SIGTERM, are waited for, and
// the parent then ends by the same signal.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace granpack::io {

// The variable through which the pool names itself to its children
// (GRANPACK_PARENT_PID=<pid>): a granpack child then stops with its parent
// (cli/signals.h `stop_with_parent`); other programs ignore it.
inline constexpr const char* kParentPidVariable = "GRANPACK_PARENT_PID";

struct Job {
  std::vector<std::string> arguments;  // argv[1...] of the executable
  std::filesystem::path log;           // stdout + stderr (its folder must exist)
};

struct JobOutcome {
  std::size_t index = 0;  // into the job list
  int exit_code = 0;      // the child's exit status, or -signal when it was killed
  bool started = false;   // false: never started (spawn failed, or stopped before)
  double wall_s = 0.0;
};

// Called as each job ends, in the order they end; returning false stops the
// pool: the jobs still running get SIGTERM and are waited for (their
// outcomes are only in the returned list), the rest are not started.
using JobFinished = std::function<bool(const JobOutcome&)>;

struct PoolSettings {
  std::filesystem::path executable;
  std::vector<std::string> environment;  // "NAME=value" overrides
  std::size_t slots = 1;
};

// Outcomes of all jobs, by index. Spawn failures are outcomes with
// started = false and exit_code 127.
std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const PoolSettings& settings, const JobFinished& on_finish);

// `name` as the shell would run it: itself where it holds a '/', else the
// first executable of that name on PATH; empty where there is none.
std::filesystem::path find_program(const std::string& name);
// The running program (readlink of /proc/self/exe).
std::filesystem::path current_executable();
// Cores this process may run on (sched_getaffinity), at least 1.
std::size_t available_cores();

}  // namespace granpack::io
