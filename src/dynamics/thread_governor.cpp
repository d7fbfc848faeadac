#include "dynamics/thread_governor.h"

#include <omp.h>

#include <algorithm>
#include <chrono>

#include "dynamics/parallel.h"

namespace granpack {

ThreadPolicy& thread_policy() {
  static ThreadPolicy policy;
  return policy;
}

ThreadGovernor& thread_governor() {
  thread_local ThreadGovernor governor;
  return governor;
}

void apply_thread_policy(const ThreadPolicy& policy) {
  thread_policy() = policy;
  if (policy.max_threads > 0) omp_set_num_threads(policy.max_threads);
  thread_governor() = ThreadGovernor{};
}

void tick_thread_governor(std::size_t n) {
  if (n < parallel_min_grains()) return;  // one thread whatever the governor says: nothing to time
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  thread_governor().tick(now, thread_policy());
}

int parallel_threads(std::size_t n) {
  return n < parallel_min_grains() ? 1 : thread_governor().threads(thread_policy());
}

int ThreadGovernor::most(const ThreadPolicy& policy) {
  return policy.max_threads > 0 ? policy.max_threads : omp_get_max_threads();
}

int ThreadGovernor::threads(const ThreadPolicy& policy) const {
  if (!policy.adaptive || running_ == 0) return most(policy);
  return running_;
}

void ThreadGovernor::settle(std::uint64_t gap) {
  checking_ = false;
  running_ = chosen_;
  gap_ = until_check_ = gap;
  settled_ = Clock{};
  warm_up_ = true;
}

bool ThreadGovernor::is_pause(double interval) const {
  return settled_.steps >= schedule_.window_steps && interval > schedule_.pause_factor * settled_.mean();
}

void ThreadGovernor::check_step(double interval) {
  trial_.time += interval;
  ++trial_.steps;
  if (trial_.steps < schedule_.window_steps) return;
  const bool slower = trial_.mean() >= settled_.mean();
  if (!slower && trial_.time < schedule_.window_seconds) return;
  ++checks_;
  if (!slower && trial_.mean() < (1.0 - schedule_.margin) * settled_.mean()) {
    chosen_ = running_;
    settle(schedule_.first_check);  // confirm a change soon
  } else {
    settle(std::min(4 * gap_, schedule_.longest_gap));
  }
}

void ThreadGovernor::tick(double now, const ThreadPolicy& policy) {
  const int m = most(policy);
  const double interval = now - last_tick_;
  last_tick_ = now;
  if (!policy.adaptive || m <= 1) {
    chosen_ = running_ = m;
    checking_ = false;
    return;
  }
  if (chosen_ != 1 && chosen_ != m) {  // first tick, or the policy changed: start with the most threads
    chosen_ = m;
    settle(schedule_.first_check);
    return;
  }
  if (warm_up_) {
    warm_up_ = false;
    return;
  }
  if (is_pause(interval)) return;
  if (checking_) {
    check_step(interval);
    return;
  }
  settled_.time += interval;
  ++settled_.steps;
  if (until_check_ > 0) --until_check_;
  if (until_check_ > 0 || settled_.steps < schedule_.window_steps || settled_.time < schedule_.window_seconds) return;
  checking_ = true;  // a trial of the other count
  running_ = chosen_ == 1 ? m : 1;
  trial_ = Clock{};
  warm_up_ = true;
}

}  // namespace granpack
