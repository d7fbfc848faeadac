#include "protocol/relaxation_schedule.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "measure/contacts.h"
#include "protocol/newton_polish.h"
#include "response/vibrational_modes.h"

namespace granpack {

namespace {

// Modes above the zero modes that Lanczos computes: the lowest is wanted,
// a few more let it converge as fast as for one.
constexpr int kLowModes = 4;

struct Extremes {
  double omega_min = 0.0, omega_max = 0.0;
  std::string why_not;  // empty when both are known
};

Extremes network_extremes(const System& state, double alpha) {
  Extremes e;
  try {
    ModesOptions o;
    o.alpha = alpha;
    o.count = kLowModes;
    o.highest = true;
    const VibrationalModes modes = vibrational_modes(state, o);
    if (!modes.converged) return {0.0, 0.0, "the Lanczos iteration did not converge: " + modes.message};
    if (modes.unstable_modes > 0) return {0.0, 0.0, fmt::format("the network has {} unstable modes", modes.unstable_modes)};
    for (Eigen::Index k = 0; k < modes.eigenvalues.size() && e.omega_min == 0.0; ++k)
      if (modes.vibrates(k)) e.omega_min = std::sqrt(modes.eigenvalues(k));
    if (e.omega_min == 0.0) return {0.0, 0.0, "no nonzero mode was found"};
    e.omega_max = std::sqrt(modes.highest_eigenvalue);
  } catch (const InputError& error) {
    e.why_not = error.what();
  }
  return e;
}

}  // namespace

double spectral_time_step(const System& state, double alpha) {
  return kRelaxationStepTimesFrequency / std::sqrt(highest_frequency_squared_bound(state, alpha));
}

RelaxationSchedule relaxation_schedule(const System& state, double alpha, double given_damping) {
  RelaxationSchedule r;
  const auto t0 = std::chrono::steady_clock::now();
  const Extremes e = network_extremes(state, alpha);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double pair = std::sqrt(state.last_forces().max_contact_frequency2);
  if (e.why_not.empty()) {
    r.omega_min = e.omega_min;
    r.omega_max = std::max(e.omega_max, pair);
    r.omega_max_source = e.omega_max >= pair ? "network (Lanczos)" : "stiffest pair";
    r.time_step = kRelaxationStepTimesFrequency / r.omega_max;
  } else {
    r.time_step = spectral_time_step(state, alpha);
    r.omega_max = kRelaxationStepTimesFrequency / r.time_step;
    r.omega_max_source = "Gershgorin bound";
  }
  if (!std::isfinite(r.time_step) || !(r.time_step > 0.0))
    throw InputError("relaxation: the packing has no contact to set a time step by");
  r.force_floor = force_ratio_floor(state);
  const double contacts = static_cast<double>(std::max<std::size_t>(1, contact_records(state).size()));
  r.stress_floor = r.force_floor * state.last_forces().stress.norm() / std::sqrt(contacts);
  if (given_damping > 0.0) {
    r.damping = {given_damping, given_damping};
    r.damping_rule = "given (--damping)";
  } else if (r.omega_min) {
    r.damping = {2.0 * *r.omega_min, 2.0 * *r.omega_min};
    r.damping_rule = "2 omega_min: critical damping of the slowest mode";
  } else {
    r.damping = default_moduli_damping(alpha, r.time_step);
    r.damping_rule = fmt::format("{:g} / dt (the slowest mode is unknown: {})", r.damping.translational * r.time_step, e.why_not);
  }
  return r;
}

void apply_schedule(const RelaxationSchedule& schedule, StrainStepSettings& settings) {
  settings.time_step = schedule.time_step;
  settings.damping = schedule.damping;
  const double window = std::ceil(2.0 / (schedule.damping.translational * schedule.time_step));
  settings.stress_window = std::max(settings.check_interval, static_cast<std::uint64_t>(window));
  settings.force_tolerance = std::max(settings.force_tolerance, schedule.force_floor);
  settings.stress_floor = schedule.stress_floor;
}

}  // namespace granpack
