// Acoustics (acoustics.h, Eqs. (1), (2)): a hand value and the round trip.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "theory/acoustics.h"

using namespace granpack::theory;

TEST(Acoustics, HandValue) {
  // phi = 0.5, rho_g = 2000 -> rho = 1000; mu = 1e8 -> v_s = sqrt(1e5);
  // K + 4mu/3 = 4e8 -> v_p = sqrt(4e5) = 2 v_s.
  const SoundSpeeds v = sound_speeds(4e8 - 4e8 / 3.0, 1e8, 0.5, 2000.0);
  EXPECT_NEAR(v.density, 1000.0, 1e-12);
  EXPECT_NEAR(v.s_wave, std::sqrt(1e5), 1e-12);
  EXPECT_NEAR(v.p_wave, std::sqrt(4e5), 1e-12);
  EXPECT_NEAR(v.ratio, 2.0, 1e-15);
}

TEST(Acoustics, RoundTrip) {
  // moduli -> velocities -> moduli: a square root and a square, 1e-12 relative.
  for (double K : {1e6, 2.25e8, 3e9})
    for (double mu : {1e5, 1.35e8, 5e9}) {
      const SoundSpeeds v = sound_speeds(K, mu, 0.63, 2600.0);
      const Moduli m = moduli_from_sound_speeds(v.p_wave, v.s_wave, 0.63, 2600.0);
      EXPECT_NEAR(m.bulk, K, 1e-12 * (K + mu));  // K = rho v_p^2 - 4/3 mu: cancellation scales with K + mu
      EXPECT_NEAR(m.shear, mu, 1e-12 * mu);
    }
}

TEST(Acoustics, RejectsImpossibleVelocities) {
  // v_p < (2/sqrt 3) v_s means K < 0.
  EXPECT_THROW(moduli_from_sound_speeds(100.0, 100.0, 0.6, 2600.0), granpack::InputError);
  EXPECT_THROW(sound_speeds(1e8, 1e8, 1.2, 2600.0), granpack::InputError);
}
