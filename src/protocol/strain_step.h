// One strain test of the paper's moduli protocol (Sec. IV C, docs/physics.md
// "Elastic moduli by strain steps"), on a copy of an equilibrium state:
//   1. the moduli law: tangential stiffness alpha k_t restored with fresh
//      springs (F_t = 0) and a large mu_f (no contact slides; alpha = 0:
//      no tangential force at all), grains at rest (`moduli_state`);
//   2. an affine step de at t = 0: H -> (I + de) H, x -> (I + de) x, the
//      springs integrate de d (one static evaluation with the strain, no
//      grain motion): the stress right after it gives the affine
//      ("MD AM", point B of Fig. 8) modulus;
//   3. relaxation at fixed cell with the damped dynamics (integrator.h),
//      sigma(t) sampled at logarithmically spaced steps for the traces,
//      until the force ratio and, where tangential forces act, the torque
//      ratio (all grains, measure/packing_measures.h) both fall below a
//      tolerance, and the stress has settled: the relaxed (t -> infinity)
//      stress. The force test alone does not bound the stress: a mode of
//      frequency omega carries a force omega^2 times its displacement, so
//      the slow shear modes of a frictionless packing, which hold most of
//      the stress still to relax, hardly show in the force ratio
//      (bench/results/2026-12-25-choices-in-the-code.md, "The strain step's stress test").
// Stresses are Love–Weber, COMPRESSIVE positive, as the engine reports them;
// elastic_moduli.h turns the changes into tension-positive moduli.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "dynamics/integrator.h"

namespace granpack {

// Coulomb coefficient of the moduli law: "large", so that no contact slides
// under a strain of 1e-4 or less (|F_t| / F_n stays far below it).
inline constexpr double kModuliFriction = 1e6;

// The law of the strain steps: alpha k_t, the tangential law (no-slip
// Mindlin, or Appendix A's microslip) and the Coulomb coefficient (large
// by default, so that nothing slides; the microslip law needs a finite one
// to differ from the no-slip spring: theta -> 1 as mu_f -> infinity).
struct ModuliLaw {
  double alpha = 1.0;
  TangentialLaw tangential = TangentialLaw::Mindlin;  // used when alpha > 0
  double friction = kModuliFriction;
  // The packing's own springs (a packing held by friction): its stored
  // tangential forces, its law's tangential part and alpha are kept; only
  // mu_f is `friction` (large: the stick response; the law's: sliding
  // allowed). alpha and tangential are then unused.
  bool own_springs = false;
};

// The equilibrium state with the moduli law of step 1 (fresh springs, or
// the packing's own; velocities and spins zeroed, forces primed).
System moduli_state(const System& packing, const ModuliLaw& law);
inline System moduli_state(const System& packing, double alpha) { return moduli_state(packing, ModuliLaw{.alpha = alpha}); }

// Global damping of the relaxation when none is given: gamma dt = 2e-3 with
// tangential stiffness, 6e-4 without: each the value tried that relaxed a
// simple shear in the fewest steps. Frictionless packings have
// soft shear modes (mu ~ 10 p) that the larger damping overdamps; the
// optimum is about twice their frequency, so larger packings (softer
// long-wave modes) may want less
// (bench/results/2026-12-25-choices-in-the-code.md, "Default damping of the strain steps").
GlobalDamping default_moduli_damping(double alpha, double time_step);

struct StrainStepSettings {
  double time_step = 0.0;  // dt [s]
  GlobalDamping damping;   // gamma, gamma_r [1/s]
  // Relaxed when the force ratio and the torque ratio are both below
  // max(relative_tolerance * (the larger of the two right after the step),
  // force_tolerance), and the stress has settled (below).
  // relaxation_schedule.h raises force_tolerance to the round-off floor.
  double relative_tolerance = 1e-5;
  double force_tolerance = 1e-12;
  // The stress has settled when twice its change over the last window of
  // stress_window steps is at most relative_tolerance times its change
  // since the step (Frobenius norms): for a residual decaying as
  // exp(-t / tau), with the window tau, what is left is 1.6x the last
  // window's change. 0: no stress test (the force test alone). A change
  // below stress_floor [Pa] (round-off: relaxation_schedule.h) also counts as settled.
  std::uint64_t stress_window = 0;
  double stress_floor = 0.0;
  std::uint64_t check_interval = 50;   // steps between equilibrium checks
  std::uint64_t max_steps = 2000000;
  int samples_per_decade = 20;         // trace density (log-spaced steps)
};

struct StressSample {
  std::uint64_t step;
  double time;                 // since the step [s]
  Mat3 stress;                 // compressive positive [Pa] (2D: [N/m])
};

struct StrainStepResult {
  Mat3 strain = Mat3::Zero();  // de, tension positive
  Mat3 stress_before = Mat3::Zero(), stress_affine = Mat3::Zero(), stress_relaxed = Mat3::Zero();
  std::vector<StressSample> trace;  // step 0 is the affine stress
  bool converged = false;
  std::uint64_t steps = 0;
  double unbalanced_after_step = 0.0;  // force ratio right after the affine step
  double unbalanced_final = 0.0;       // force ratio at the end
  double torque_after_step = 0.0;      // torque ratio right after the affine step (0 without tangential forces)
  double torque_final = 0.0;           // torque ratio at the end
  double tolerance = 0.0;              // the ratio both had to reach
  // Contacts at the Coulomb limit (measure/contacts.h) before the step and
  // once relaxed: with a real mu_f, those the step made slide.
  std::size_t mobilised_before = 0, mobilised_after = 0;
};

// Checkpoints inside a relaxation (io/checkpoint_sink.h): `at_check`
// sees the system being relaxed at every check that did not end the
// relaxation, with the result so far and where it stands; a relaxation
// resumed from such a point goes on with the next step.
struct RelaxationPoint {
  std::uint64_t steps = 0;          // relaxation steps done
  std::uint64_t next_sample = 1;    // strain step: the step of the next trace sample
  Mat3 last_stress = Mat3::Zero();  // strain step: the stress of the last step
  // Strain step: the stress at the start of the current stress window, and
  // whether the last finished window found it settled.
  std::uint64_t window_start = 0;
  Mat3 window_stress = Mat3::Zero();
  bool stress_settled = false;
};
using RelaxationCheck = std::function<void(const System& relaxing, const StrainStepResult& partial, const RelaxationPoint& point)>;
struct ResumedRelaxation {
  std::optional<System> system;  // the relaxing state of the checkpoint (moved from)
  StrainStepResult partial;
  RelaxationPoint point;
};

// `state` is the output of moduli_state (or a relaxation of it); it is
// copied, not changed (with `resume`, the strain step continues instead).
StrainStepResult strain_step(const System& state, const Mat3& strain, const StrainStepSettings& settings,
                             const RelaxationCheck& at_check = {}, ResumedRelaxation* resume = nullptr);

// Relaxes `state` in place at fixed cell with the same dynamics until the
// force and torque ratios are below `tolerance`; returns whether it got there.
// resume_steps > 0: `state` is a checkpoint taken after that many steps.
bool settle(System& state, const StrainStepSettings& settings, double tolerance, std::uint64_t* steps = nullptr,
            const RelaxationCheck& at_check = {}, std::uint64_t resume_steps = 0);

}  // namespace granpack
