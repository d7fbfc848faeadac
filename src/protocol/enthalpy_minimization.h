// FIRE 2.0 on the enthalpy (dynamics/enthalpy_fire.h) until the grains are
// balanced and the stress has reached p_t: the loop, its stop criteria,
// its checks (every check_interval iterations: the full measurement of
// measure/packing_measures.h) and its checkpoint hook. It ends
//   converged  force ratio, torque ratio (where tangential forces act) and
//              stress deviation (protocol/newton_polish.h) within tolerance;
//   stalled    (with a stall window) over the last window of stall_window
//              iterations, the geometric mean of the force ratio at the
//              checks is at most stall_ceiling but not half that of the
//              window before: FIRE is wandering through rearrangements,
//              and the caller may hand the state on (the next
//              decompression stage, or the Newton polish, which needs no
//              such descent). Means over windows, not the best value: a
//              single low check would make steady progress look stalled;
//   stuck      FIRE 2.0's stop: the power stayed negative for
//              max_negative_steps iterations in a row;
//   budget     max_iterations spent.
#pragma once

#include <cstdint>
#include <limits>
#include <functional>
#include <string>

#include "dynamics/enthalpy_fire.h"
#include "measure/packing_measures.h"

namespace granpack {

// The stall test's memory (a checkpoint carries it): the window under way
// and the mean of the one before (none yet: the largest double, which JSON keeps).
struct FireStall {
  std::uint64_t window_start = 0;
  double log_sum = 0.0;  // of the force ratios at this window's checks
  std::uint64_t checks = 0;
  double previous_mean_log = std::numeric_limits<double>::max();
};

struct EnthalpyMinimizationSettings {
  EnthalpyFireSettings fire;
  double force_tolerance = 1e-6;   // on the force ratio and the torque ratio
  double stress_tolerance = 1e-4;  // on the stress deviation
  std::uint64_t check_interval = 100;
  std::uint64_t max_iterations = 0;
  std::uint64_t max_negative_steps = 2000;
  std::uint64_t stall_window = 0;  // 0: no stall test
  double stall_ceiling = 0.0;
  // Called at the top of every check with the state a resumed run needs.
  std::function<void(const EnthalpyFireState&, const ForceSummary&, const FireStall&)> at_check;
  const EnthalpyFireState* resume = nullptr;  // with resume_forces and resume_stall: continue from a check
  const ForceSummary* resume_forces = nullptr;
  const FireStall* resume_stall = nullptr;
};

struct EnthalpyMinimizationResult {
  bool converged = false;
  bool stalled = false;   // see the header (not converged)
  std::string diagnosis;  // why not
  std::uint64_t iterations = 0;
  double force_ratio = 0.0, torque_ratio = 0.0, stress_deviation = 0.0, pressure = 0.0;
};

using MinimizationObserver = std::function<void(std::uint64_t iteration, const PackingMeasures& m)>;

EnthalpyMinimizationResult minimize_enthalpy(System& system, const EnthalpyMinimizationSettings& settings,
                                             const MinimizationObserver& observer = {});

}  // namespace granpack
