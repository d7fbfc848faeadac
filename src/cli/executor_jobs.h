// Where a sweep's jobs run (`granpack sweep --executor`, docs/python.md
// "Sweeps on Dask or MPI"): the local process pool (io/process_pool.h), or
// an executor of the Python package's granpack.sweep. To a Dask scheduler
// the jobs go through `python3 -m granpack.sweep --serve dask://HOST:PORT`,
// a child this process starts; under `python3 -m granpack.sweep` (MPI, or
// any executor) this process is the child and the jobs go to its parent
// over two pipes ("pipe:R,W", not for users). Each job is a JSON line
// {"index", "arguments", "log"}, the list ends with {"end": true}, and each
// outcome comes back, as its job ends, as {"index", "exit_code",
// "started", "wall_s"} once the job's files and log are in place.
#pragma once

#include <string>
#include <vector>

#include "io/process_pool.h"
#include "core/error.h"

namespace granpack::cli {

using io::Job;
using io::JobFinished;
using io::JobOutcome;
using io::PoolSettings;
using io::available_cores;
using io::current_executable;
using io::run_jobs;

// The executor went away while jobs were under way (a scheduler or its
// server that died): exit 2 like an executor that cannot be used, but the
// jobs that finished are in place, so the caller keeps them.
class ExecutorLost : public InputError {
 public:
  using InputError::InputError;
};

struct Executor {
  enum class Kind { Local, Dask, Pipe } kind = Kind::Local;
  std::string url = "local";
  int read_fd = -1, write_fd = -1;  // Pipe: outcomes in, jobs out
};

// "local", "dask://HOST:PORT" or "pipe:R,W"; InputError naming --executor
// (and, for "mpi", the mpirun command that runs a sweep on MPI).
Executor parse_executor(const std::string& url);

// run_jobs (io/process_pool.h) on the executor; `local` says how the
// local pool runs them. An executor that cannot be reached or lacks its
// Python package ends in InputError with its message (exit 2).
std::vector<JobOutcome> run_jobs_on(const Executor& executor, const std::vector<Job>& jobs, const PoolSettings& local,
                                    const JobFinished& on_finish);

}  // namespace granpack::cli
