// When to use OpenMP threads, and how many. Each parallel loop of a step
// costs a fork and a barrier (microseconds, far more when another process
// competes for the cores); below a few thousand grains that exceeds the
// work per step, so small systems run on one thread. Above that, the step
// loops use the count the thread governor chose (dynamics/thread_governor.h).
// Results do not depend on either: every parallel loop gives the same bits
// on any thread count (tests set the threshold to 0 to check exactly that
// on small systems).
#pragma once

#include <cstddef>

namespace granpack {

inline std::size_t& parallel_min_grains() {
  static std::size_t threshold = 4096;
  return threshold;
}

// Threads for a step loop over n grains: 1 below parallel_min_grains(),
// else the governor's current count.
int parallel_threads(std::size_t n);

}  // namespace granpack
