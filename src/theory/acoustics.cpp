#include "theory/acoustics.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "theory/validate.h"

namespace granpack::theory {

namespace {

double density_of(double phi, double grain_density) {
  require_open_interval("phi", phi, 0.0, 1.0, "volume fraction");
  require_positive("rho_g", grain_density, "grain density, kg/m^3");
  return phi * grain_density;
}

}  // namespace

SoundSpeeds sound_speeds(double bulk, double shear, double phi, double grain_density) {
  require_non_negative("K", bulk, "bulk modulus, Pa");
  require_positive("mu", shear, "shear modulus, Pa");
  const double rho = density_of(phi, grain_density);
  SoundSpeeds v;
  v.density = rho;
  v.p_wave = std::sqrt((bulk + 4.0 * shear / 3.0) / rho);  // Eq. (1)
  v.s_wave = std::sqrt(shear / rho);                      // Eq. (2)
  v.ratio = v.p_wave / v.s_wave;
  return v;
}

Moduli moduli_from_sound_speeds(double p_wave, double s_wave, double phi, double grain_density) {
  require_positive("v_p", p_wave, "P-wave speed, m/s");
  require_positive("v_s", s_wave, "S-wave speed, m/s");
  const double rho = density_of(phi, grain_density);
  Moduli m;
  m.shear = rho * s_wave * s_wave;
  m.bulk = rho * p_wave * p_wave - 4.0 * m.shear / 3.0;
  if (m.bulk < 0.0)
    throw InputError(fmt::format("v_p = {}: must be >= (2/sqrt(3)) v_s = {} m/s (else K < 0)", p_wave,
                                 2.0 / std::sqrt(3.0) * s_wave));
  return m;
}

}  // namespace granpack::theory
