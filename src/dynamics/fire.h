// FIRE, the fast inertial relaxation engine (Bitzek, Koskinen, Gähler,
// Moseler & Gumbsch, PRL 97, 170201, 2006), as an accelerated relaxation
// at fixed cell for frictionless stages (SPEC §4). Each iteration is one
// undamped velocity-Verlet step of length dt followed by the FIRE mixing
//   P = sum_i F_i . u_i
//   P > 0: u <- (1 - a) u + a |u| F/|F|; after N_min such steps dt grows by
//          f_inc (up to dt_max) and a shrinks by f_a
//   P <= 0: u <- 0, dt shrinks by f_dec, a <- a_start
// with the paper's defaults. |u| and |F| are norms over all grains.
// Rotations are left to the dynamics (no torques without tangential forces).
#pragma once

#include "dynamics/system.h"

namespace granpack {

struct FireParameters {
  int n_min = 5;
  double f_inc = 1.1;
  double f_dec = 0.5;
  double alpha_start = 0.1;
  double f_alpha = 0.99;
  double dt_max_factor = 10.0;  // dt_max = dt_max_factor * dt_start
};

struct FireState {
  FireParameters parameters;
  double dt = 0.0;      // current step [s]
  double dt_max = 0.0;
  double alpha = 0.1;
  int positive_steps = 0;

  FireState(double dt_start, const FireParameters& p = {});
};

// One FIRE iteration. Returns the force summary of the new configuration.
ForceSummary fire_step(System& system, FireState& state);

}  // namespace granpack
