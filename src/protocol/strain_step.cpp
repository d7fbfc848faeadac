#include "protocol/strain_step.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "measure/contacts.h"
#include "protocol/relaxation.h"

namespace granpack {

namespace {

void validate(const StrainStepSettings& s) {
  if (!(s.time_step > 0.0)) throw InputError(fmt::format("strain step: time step {} must be > 0 [s]", s.time_step));
  if (!(s.damping.translational > 0.0))
    throw InputError(fmt::format("strain step: damping {} must be > 0 [1/s] (the relaxation needs it)", s.damping.translational));
  if (!(s.relative_tolerance > 0.0 && s.relative_tolerance < 1.0))
    throw InputError(fmt::format("strain step: relative tolerance {} must lie in (0, 1)", s.relative_tolerance));
  if (s.check_interval == 0) throw InputError("strain step: check interval must be >= 1");
  if (s.stress_window > 0 && s.stress_window < s.check_interval)
    throw InputError(fmt::format("strain step: stress window {} is shorter than the check interval {}", s.stress_window,
                                 s.check_interval));
}

void stop_grains(System& system) {
  for (auto& v : system.particles().velocity) v.setZero();
  for (auto& w : system.particles().omega) w.setZero();
}

// Damped dynamics at fixed cell until the force and torque ratios are below
// `tolerance` and settled(steps) holds, or the budget is spent;
// `sample(step, summary)` sees every step, settled(steps) every check,
// `at_check(steps)` every check that did not end it (a safe point:
// resuming with start = steps goes on with the next step).
template <class Sample, class Settled, class Check>
bool damped_relaxation(System& system, const StrainStepSettings& s, double tolerance, std::uint64_t& steps,
                       BalanceRatios& ratio, Sample sample, Settled settled, Check at_check, std::uint64_t start) {
  if (start == 0) {
    ratio = current_balance(system);
    if (ratio.worst() < tolerance && settled(0)) return true;
  }
  for (steps = start + 1;; ++steps) {
    const ForceSummary f = velocity_verlet_step(system, s.time_step, Mat3::Zero(), s.damping);
    sample(steps, f);
    if (steps % s.check_interval == 0 || steps >= s.max_steps) {
      ratio = current_balance(system);
      const bool stress_settled = settled(steps);  // every check: it keeps the stress windows
      if (ratio.worst() < tolerance && stress_settled) return true;
      if (steps >= s.max_steps) return false;
      at_check(steps);
    }
  }
}

}  // namespace

GlobalDamping default_moduli_damping(double alpha, double time_step) {
  const double gamma = (alpha > 0.0 ? 2e-3 : 6e-4) / time_step;
  return {gamma, gamma};
}

System moduli_state(const System& packing, const ModuliLaw& moduli) {
  const double alpha = moduli.alpha;
  System state = packing;
  ContactLaw law = packing.law();
  if (!moduli.own_springs) {
    law.alpha = alpha;
    law.tangential = alpha > 0.0 ? moduli.tangential : TangentialLaw::None;
  }
  law.friction = moduli.friction;
  law.validate();  // the requests have checked alpha and mu_f with their own names (workflow/)
  state.set_law(law);
  if (!moduli.own_springs) state.clear_history();  // fresh springs: F_t = 0
  stop_grains(state);
  prime_forces(state);
  return state;
}

bool settle(System& state, const StrainStepSettings& s, double tolerance, std::uint64_t* steps, const RelaxationCheck& at_check,
            std::uint64_t resume_steps) {
  validate(s);
  std::uint64_t n = 0;
  BalanceRatios ratio;
  const bool ok = damped_relaxation(
      state, s, tolerance, n, ratio, [](std::uint64_t, const ForceSummary&) {}, [](std::uint64_t) { return true; },
      [&](std::uint64_t done) {
        if (at_check) at_check(state, StrainStepResult{}, RelaxationPoint{.steps = done, .next_sample = 0});
      },
      resume_steps);
  stop_grains(state);
  prime_forces(state);
  if (steps) *steps = n;
  return ok;
}

StrainStepResult strain_step(const System& state, const Mat3& strain, const StrainStepSettings& s, const RelaxationCheck& at_check,
                             ResumedRelaxation* resume) {
  validate(s);
  System system = resume ? std::move(*resume->system) : state;
  StrainStepResult r;
  RelaxationPoint at;  // steps is kept by damped_relaxation; the rest here
  if (resume) {
    r = resume->partial;
    at = resume->point;
  } else {
    r.strain = strain;
    r.stress_before = prime_forces(system).stress;
    r.mobilised_before = mobilised_contacts(system);

    // The affine step: cell and grains map by (I + de); the springs see de d.
    const Mat3 map = Mat3::Identity() + strain;
    for (auto& x : system.particles().position) x = map * x;
    system.cell().deform(strain);
    StepIncrement affine;
    affine.strain = strain;
    affine.has_strain = true;
    r.stress_affine = system.compute_forces(affine).stress;
    r.trace.push_back({0, 0.0, r.stress_affine});
    const BalanceRatios after = current_balance(system);
    r.unbalanced_after_step = after.force;
    r.torque_after_step = after.torque;
    r.tolerance = std::max(s.relative_tolerance * after.worst(), s.force_tolerance);
    at.last_stress = at.window_stress = r.stress_affine;
  }

  // Relaxation, sampled at steps growing by 10^(1/samples_per_decade).
  const double growth = std::pow(10.0, 1.0 / std::max(1, s.samples_per_decade));
  BalanceRatios final_ratio{r.unbalanced_final, r.torque_final};
  r.converged = damped_relaxation(
      system, s, r.tolerance, r.steps, final_ratio,
      [&](std::uint64_t step, const ForceSummary& f) {
        at.last_stress = f.stress;
        if (step < at.next_sample) return;
        r.trace.push_back({step, static_cast<double>(step) * s.time_step, f.stress});
        at.next_sample = std::max(step + 1, static_cast<std::uint64_t>(std::ceil(static_cast<double>(step) * growth)));
      },
      [&](std::uint64_t step) {
        if (s.stress_window == 0) return true;
        if (step >= at.window_start + s.stress_window) {
          const double change = (at.last_stress - at.window_stress).norm();
          at.stress_settled =
              2.0 * change <= std::max(s.relative_tolerance * (at.last_stress - r.stress_before).norm(), s.stress_floor);
          at.window_start = step;
          at.window_stress = at.last_stress;
        }
        return at.stress_settled;
      },
      [&](std::uint64_t done) {
        if (!at_check) return;
        at.steps = done;
        at_check(system, r, at);
      },
      resume ? resume->point.steps : 0);
  r.unbalanced_final = final_ratio.force;
  r.torque_final = final_ratio.torque;
  r.stress_relaxed = at.last_stress;
  r.mobilised_after = mobilised_contacts(system);
  if (r.trace.back().step != r.steps)
    r.trace.push_back({r.steps, static_cast<double>(r.steps) * s.time_step, r.stress_relaxed});
  return r;
}

}  // namespace granpack
