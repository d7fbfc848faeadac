// The time step and global damping of a damped relaxation at fixed cell
// (the strain steps' relaxation, the settling before a sound pulse), taken
// from the spectrum of the packing's contact network (docs/physics.md
// "Time step and damping of the strain-step relaxation"):
//   dt    = 0.2 / omega_max, omega_max the highest mode of the network
//           (Lanczos), or the stiffest pair's frequency where that is higher
//           (a rattler's contact): at least 31 steps per period of the
//           fastest mode, 10x inside velocity Verlet's stability edge
//           omega dt = 2. Where the spectrum cannot be computed, omega_max
//           is the Gershgorin bound on every contact mode;
//   gamma = 2 omega_min, omega_min the lowest nonzero mode of the network
//           (rattlers removed; shift-invert Lanczos): critical damping of
//           the slowest mode. Under a global damping gamma a mode of
//           frequency omega decays at gamma/2 when omega >= gamma/2 and at
//           about omega^2/gamma below, so gamma = 2 omega_min maximises the
//           slowest decay rate over the spectrum, which is then omega_min.
// The paper fixes neither rule: its step is a fraction of the time a shear
// wave crosses a grain (Appendix D), which at low pressure lies far below
// the stiffest contact's bound
// (bench/results/2026-12-25-choices-in-the-code.md, "The paper's step at low pressure"),
// and it damps "to get the simulations to equilibrate to the final answer
// in a reasonable amount of computer time" (Sec. II E); the relaxed state it
// measures "is supposed to be independent on the type of damping used"
// (Appendix B).
#pragma once

#include <optional>
#include <string>

#include "protocol/strain_step.h"

namespace granpack {

// dt omega_max of the relaxation's step (see above; the sound pulse takes the same).
inline constexpr double kRelaxationStepTimesFrequency = 0.2;

// 0.2 / the Gershgorin bound on omega_max of every contact with tangential
// stiffness alpha (0: frictionless) [s]: safe without a spectrum.
double spectral_time_step(const System& state, double alpha);

struct RelaxationSchedule {
  double time_step = 0.0;         // [s]
  GlobalDamping damping;          // [1/s], translations and spins alike
  double omega_max = 0.0;         // [rad/s]
  std::string omega_max_source;   // "network (Lanczos)", "stiffest pair" or "Gershgorin bound"
  std::optional<double> omega_min;  // [rad/s]: none where the spectrum could not be computed
  std::string damping_rule;       // how gamma was chosen, in words
  // The round-off floor of the force ratio (newton_polish.h
  // force_ratio_floor): a tolerance below it could never be reached.
  double force_floor = 0.0;
  // ... and of the stress [Pa]: each contact force carries a relative error
  // of about force_floor, independently, so their sum, the stress, carries
  // |sigma| force_floor / N_contacts^(1/2).
  double stress_floor = 0.0;
  double seconds = 0.0;           // spent on the spectrum
};

// The schedule of a relaxation of `state` (fresh springs with the moduli
// law at `alpha`, forces primed: strain_step.h moduli_state). given_damping
// > 0 replaces the rule for gamma. Where the spectrum cannot be computed
// (no rigid network, Lanczos not converged, unstable modes), dt comes from
// the Gershgorin bound and gamma from default_moduli_damping's per-step
// rule, and damping_rule says why.
RelaxationSchedule relaxation_schedule(const System& state, double alpha, double given_damping = 0.0);

// The schedule in the strain steps' settings: dt, gamma, the stress
// window 2 / gamma (1 / omega_min under the rule: the slowest decay time;
// strain_step.h StrainStepSettings::stress_window; at least one check
// interval), and the floors of force and stress as the least tolerances.
void apply_schedule(const RelaxationSchedule& schedule, StrainStepSettings& settings);

}  // namespace granpack
