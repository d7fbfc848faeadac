// Velocity Verlet for translations and rotations (Sec. II E, Eqs. (25)
// and (26)), with the paper's global viscous damping on velocities relative to
// the affine flow of the cell: -gamma m u and -gamma_r I w.
//
// One step of length dt with an affine strain increment de:
//   u += dt/2 (F/m - gamma u);  w += dt/2 (T/I - gamma_r w)
//   x  = (I + de)(x + u dt);    H  = (I + de) H
//   forces at the new positions (the springs integrate u dt + de d)
//   u += dt/2 (F/m - gamma u);  w += dt/2 (T/I - gamma_r w)
// The damping uses the velocity at the start of each half kick, so the
// state (x, u, w, F, T) at the end of a step is all a restart needs.
#pragma once

#include <vector>

#include "dynamics/system.h"

namespace granpack {

struct GlobalDamping {
  double translational = 0.0;  // gamma [1/s]
  double rotational = 0.0;     // gamma_r [1/s]
};

// Forces for the current configuration without advancing springs; call once
// before the first step of a fresh system.
ForceSummary prime_forces(System& system);

// 2D mode: grains move in the plane and spin about its normal only.
void enforce_plane(Particles& particles);

// The drift of a step: x += u dt, then the affine map x -> (I + de) x and
// H -> (I + de) H, then the forces at the new positions (the springs
// integrate u dt + de d). Integrators build their steps from it.
ForceSummary drift(System& system, double dt, const Mat3& strain_increment);
// Advances the clock and reports the step to the blow-up monitor.
void end_step(System& system, const ForceSummary& summary, double dt);

ForceSummary velocity_verlet_step(System& system, double dt, const Mat3& strain_increment, const GlobalDamping& damping);

// Grains whose motion is prescribed (the source plane of a pulse): through
// the step they move with `velocity` and do not spin, whatever their forces.
struct DrivenGrains {
  std::vector<std::size_t> grains;
  Vec3 velocity = Vec3::Zero();
};
// The same step with the driven grains' velocities imposed after each half
// kick, so that the drift moves them by velocity dt exactly.
ForceSummary velocity_verlet_step(System& system, double dt, const Mat3& strain_increment, const GlobalDamping& damping,
                                  const DrivenGrains& driven);

}  // namespace granpack
