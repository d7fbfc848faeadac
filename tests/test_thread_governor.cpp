// The thread governor (dynamics/thread_governor.h) on a simulated clock: each
// step costs what a model of the machine says for the count it ran with.
// It must keep the faster count, judge by the mean step time (not the
// typical step), follow a change of load, and spend little on its checks.
#include <gtest/gtest.h>

#include <functional>

#include "core/error.h"
#include "dynamics/thread_governor.h"
#include "workflow/thread_options.h"

namespace granpack {
namespace {

constexpr ThreadPolicy kAuto{2, true};

struct Steps {
  std::uint64_t steps_on_one = 0, steps_on_two = 0;
  double time = 0.0;
  int last = 0;
};

// step_time(threads, step) [s]; the governor ticks at the start of each step, as in compute_forces.
Steps simulate(ThreadGovernor& g, std::uint64_t steps, const std::function<double(int, std::uint64_t)>& step_time,
             double start = 0.0) {
  Steps r;
  r.time = start;
  for (std::uint64_t s = 0; s < steps; ++s) {
    g.tick(r.time, kAuto);
    const int t = g.threads(kAuto);
    (t == 1 ? r.steps_on_one : r.steps_on_two) += 1;
    r.time += step_time(t, s);
    r.last = t;
  }
  return r;
}

// A quiet machine: two threads 1.7x faster (1.6-1.9x measured at N = 10^4,
// bench/results/2026-12-22-threads-under-load.md).
double quiet(int threads, std::uint64_t) { return threads == 2 ? 1.0e-3 : 1.7e-3; }
// One competing process: most two-thread steps are quick, but every eighth
// waits out a 6 ms time slice: mean 1.31 ms, against 1.0 ms on one thread.
double loaded(int threads, std::uint64_t step) {
  if (threads == 1) return 1.0e-3;
  return step % 8 == 7 ? 6.6e-3 : 0.5e-3;
}

TEST(ThreadGovernor, FixedPolicyNeverChanges) {
  ThreadGovernor g;
  const ThreadPolicy fixed{2, false};
  for (int s = 0; s < 10000; ++s) {
    g.tick(1e-3 * s, fixed);
    ASSERT_EQ(g.threads(fixed), 2);
  }
  EXPECT_EQ(g.checks(), 0u);
}

TEST(ThreadGovernor, KeepsTwoThreadsOnAQuietMachine) {
  ThreadGovernor g;
  const Steps r = simulate(g, 200000, quiet);
  EXPECT_EQ(r.last, 2);
  EXPECT_GT(g.checks(), 3u);
  // Each check runs one window (16 steps) on one thread; the gaps grow
  // fourfold to 16384 steps. Measured: 15 checks, 255 steps on one thread
  // (0.13 % of the run); bound 400.
  EXPECT_LT(r.steps_on_one, 400u) << r.steps_on_one;
}

TEST(ThreadGovernor, APauseBetweenStepsDoesNotCount) {
  // A quiet machine whose run stops for 2 s every 1000 steps between two
  // force evaluations (a factorisation, a checkpoint, a measurement). Counted
  // as a step, such a pause makes the kept count look slower than it is
  // (one pause in a stretch of 1024 two-thread steps triples its mean).
  ThreadGovernor g;
  const Steps r = simulate(g, 200000, [](int t, std::uint64_t s) { return quiet(t, s) + (s % 1000 == 999 ? 2.0 : 0.0); });
  EXPECT_EQ(r.last, 2);
  // Measured: 255 steps on one thread, as on the quiet machine without
  // pauses (counted as steps, the pauses put 39,213 there); bound 400.
  EXPECT_LT(r.steps_on_one, 400u) << r.steps_on_one;
}

TEST(ThreadGovernor, ChoosesOneThreadWhenTheMeanSaysSo) {
  ThreadGovernor g;
  const Steps r = simulate(g, 200000, loaded);
  EXPECT_EQ(r.last, 1);
  // The typical two-thread step (0.5 ms) is faster than one thread's; the
  // mean (1.31 ms) is not. Trials of two threads end after their first
  // window (16 steps); with gaps growing to 16384. Measured: 335 steps on
  // two threads, the run 1.0004 times the one-thread ideal; bounds 500
  // steps and 1.001.
  EXPECT_LT(r.steps_on_two, 500u) << r.steps_on_two;
  const double ideal = 200000 * 1.0e-3;
  EXPECT_LT(r.time, 1.001 * ideal) << r.time / ideal;
}

TEST(ThreadGovernor, FollowsTheLoadWhenItComesAndGoes) {
  ThreadGovernor g;
  Steps a = simulate(g, 50000, quiet);
  ASSERT_EQ(a.last, 2);
  // The load starts: within the longest gap plus two windows, one thread.
  Steps b = simulate(g, 16384 + 1000, loaded, a.time);
  EXPECT_EQ(b.last, 1);
  // The load ends: back to two threads.
  Steps c = simulate(g, 16384 + 1000, quiet, b.time);
  EXPECT_EQ(c.last, 2);
}

TEST(ThreadGovernor, ParsesThePolicy) {
  EXPECT_TRUE(parse_thread_policy("auto", "--threads").adaptive);
  EXPECT_EQ(parse_thread_policy("1", "--threads").max_threads, 1);
  EXPECT_FALSE(parse_thread_policy("1", "--threads").adaptive);
  for (const char* bad : {"0", "-1", "x", "2x", "", "100000"}) EXPECT_THROW(parse_thread_policy(bad, "--threads"), InputError) << bad;
}

}  // namespace
}  // namespace granpack
