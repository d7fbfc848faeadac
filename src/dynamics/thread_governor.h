// The thread count of the step loops, chosen from their measured speed
// (docs/performance.md "Threads under load"). With another CPU-bound
// process on the machine, a thread that shares its core with it is
// descheduled for whole time slices while the others wait at the next
// barrier: two threads then run slower than one, whatever the wait policy
// or schedule
// (bench/results/2026-12-25-choices-in-the-code.md, "Two threads beside a competing process").
// So in adaptive mode the governor times the steps with the most threads
// and with one, keeps the faster, and checks again at growing intervals
// (fourfold after each check that confirms the choice, so the checks cost
// under 1 % once the choice is settled).
// What is compared is the mean step time: that of the kept count since the
// last check, against that of a short trial of the other. Most steps with
// two threads stay fast under load and the loss is in the few that wait a
// whole time slice, which a median would not see. A trial that is slower
// than the kept count after its first window ends at once.
//
// The clock is a step boundary: System::compute_forces ticks it once per
// force evaluation. Each interval between ticks counts for the thread count
// that ran it. Results do not depend on the choice (dynamics/parallel.h), only
// the wall time does.
#pragma once

#include <cstddef>
#include <cstdint>

namespace granpack {

struct ThreadPolicy {
  // 0: omp_get_max_threads() at each tick (OMP_NUM_THREADS, omp_set_num_threads).
  int max_threads = 0;
  bool adaptive = false;  // false: always max_threads
};

// The process-wide policy (the commands' --threads, Python's set_threads:
// workflow/thread_options.h reads it from their text).
ThreadPolicy& thread_policy();
// Makes `policy` the process's; a fixed count also becomes OpenMP's
// default, so that the factorisations and BLAS use it too.
void apply_thread_policy(const ThreadPolicy& policy);

class ThreadGovernor {
 public:
  struct Schedule {
    // A check times the other count for at least this many steps and this
    // much time (after one warm-up step), several of the scheduler's time
    // slices (milliseconds): under load the cost is in the rare step that
    // waits a whole slice for a descheduled thread.
    std::uint64_t window_steps = 16;
    double window_seconds = 0.1;
    std::uint64_t first_check = 64;    // steps before the first check
    std::uint64_t longest_gap = 16384;  // the gap between checks grows fourfold up to this
    double margin = 0.05;              // the other count must be this much faster to be chosen
    // An interval this many times the kept count's mean step is a pause
    // between steps (a factorisation, a checkpoint), not a step: not counted.
    // A step that waits a whole time slice under load is under 20 times.
    double pause_factor = 50.0;
  };
  // The count for the step loops now, under `policy`.
  int threads(const ThreadPolicy& policy) const;
  // A step boundary at time `now` [s].
  void tick(double now, const ThreadPolicy& policy);

  std::uint64_t checks() const { return checks_; }

 private:
  // Step times accumulated over a stretch run with one count.
  struct Clock {
    double time = 0.0;
    std::uint64_t steps = 0;
    double mean() const { return time / static_cast<double>(steps); }
  };
  static int most(const ThreadPolicy& policy);
  void settle(std::uint64_t gap);
  void check_step(double interval);
  bool is_pause(double interval) const;

  Schedule schedule_;
  int chosen_ = 0;                // the count kept between checks
  int running_ = 0;               // the count of the step now in progress
  bool checking_ = false;         // running_ is the other count, on trial
  bool warm_up_ = false;          // the next interval is not counted (the team was just resized)
  double last_tick_ = 0.0;
  std::uint64_t until_check_ = 0, gap_ = 0, checks_ = 0;
  Clock settled_, trial_;
};

// The governor of the calling thread (each thread that drives a System has its own).
ThreadGovernor& thread_governor();
// tick() with the steady clock and the process policy, for a step of a
// System of n grains; below parallel_min_grains() (dynamics/parallel.h), where
// every count means one thread, no clock is read.
void tick_thread_governor(std::size_t n);

}  // namespace granpack
