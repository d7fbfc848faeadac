// Sound speeds of the packing from its moduli and back (Eqs. (1), (2)):
// rho = phi rho_g,
//   v_p = sqrt((K + 4 mu / 3) / rho),   v_s = sqrt(mu / rho),
// and the inverse mu = rho v_s^2, K = rho v_p^2 - 4 mu / 3, so that measured
// velocities can be put on the plots of K(p) and mu(p). SI: Pa, kg/m^3, m/s.
#pragma once

namespace granpack::theory {

struct SoundSpeeds {
  double p_wave = 0.0;  // v_p [m/s]
  double s_wave = 0.0;  // v_s [m/s]
  double ratio = 0.0;   // v_p / v_s
  double density = 0.0; // rho = phi rho_g [kg/m^3]
};

struct Moduli {
  double bulk = 0.0;   // K [Pa]
  double shear = 0.0;  // mu [Pa]
};

// K >= 0, mu > 0, phi in (0, 1), rho_g > 0.
SoundSpeeds sound_speeds(double bulk, double shear, double phi, double grain_density);
// v_p, v_s > 0 with v_p >= (2/sqrt(3)) v_s (so that K >= 0).
Moduli moduli_from_sound_speeds(double p_wave, double s_wave, double phi, double grain_density);

}  // namespace granpack::theory
