// Corrected EMT (corrected_emt.h): the analytic local exponent against a
// finite difference of ln K, the p^(1/3) -> p^(1/3 + 2a/3) crossover and
// its midpoint pressure.
#include <gtest/gtest.h>

#include <cmath>

#include "theory/corrected_emt.h"
#include "theory/emt.h"

using namespace granpack;
using namespace granpack::theory;

namespace {
const Material kGlass;
const OffsetPowerLaw kFixedPhi{0.63, 1e30, 1.0};  // phi(p) = 0.63 + ~1e-24: constant
}  // namespace

TEST(CorrectedEmt, UsesZAndPhiOfPressure) {
  // Z(p) = 6 + (p/10 MPa)^0.3 at p = 10 MPa is 7; phi = 0.63 + (1e7/1.4e10)^0.62.
  const OffsetPowerLaw Z = paper_Z_of_p_3d(), phi = paper_phi_of_p_3d();
  const CorrectedEmtPoint c = corrected_emt(kGlass, Z, phi, 1.0, 1e7);
  EXPECT_NEAR(c.Z, 7.0, 1e-14);
  EXPECT_NEAR(c.phi, 0.63 + std::pow(1e7 / 14e9, 0.62), 1e-15);
  const EmtModuli e = emt_3d(kGlass, {1e7, c.phi, 7.0, 1.0});
  EXPECT_NEAR(c.bulk, e.bulk, 1e-14 * e.bulk);
  EXPECT_NEAR(c.shear, e.shear, 1e-14 * e.shear);
}

TEST(CorrectedEmt, LogSlopeMatchesFiniteDifference) {
  // Centred difference in ln p with step 1e-4: truncation ~ 1e-8 x (third
  // derivative ~ 1), rounding ~ 1e-16 / 1e-4; 1e-7 absolute is safe.
  const OffsetPowerLaw Z = paper_Z_of_p_3d(), phi = paper_phi_of_p_3d();
  for (double p : {1e4, 1e6, 1e7, 1e8, 1e9}) {  // phi(p) of Eq. (30) exceeds 1 above ~7 GPa
    const double h = 1e-4;
    const double up = corrected_emt(kGlass, Z, phi, 1.0, p * std::exp(h)).bulk;
    const double dn = corrected_emt(kGlass, Z, phi, 1.0, p * std::exp(-h)).bulk;
    EXPECT_NEAR(corrected_emt(kGlass, Z, phi, 1.0, p).log_slope, std::log(up / dn) / (2 * h), 1e-7) << p;
    const double mu_up = corrected_emt(kGlass, Z, phi, 0.0, p * std::exp(h)).shear;
    const double mu_dn = corrected_emt(kGlass, Z, phi, 0.0, p * std::exp(-h)).shear;
    EXPECT_NEAR(corrected_emt(kGlass, Z, phi, 0.0, p).log_slope, std::log(mu_up / mu_dn) / (2 * h), 1e-7) << p;
  }
}

TEST(CorrectedEmt, CrossoverFromOneThirdToFiveNinths) {
  EXPECT_NEAR(corrected_emt_high_pressure_exponent(1.0 / 3.0), 5.0 / 9.0, 1e-15);
  const OffsetPowerLaw Z{6.0, 10e6, 1.0 / 3.0};
  // Far below p_0: 1/3 + (2/3)(1/3) x/(6 + x), x = (1e-6)^(1/3) = 0.01 -> 1/3 + 3.7e-4.
  EXPECT_NEAR(corrected_emt(kGlass, Z, kFixedPhi, 1.0, 10.0).log_slope, 1.0 / 3.0, 1e-3);
  // Far above: x = (1e15)^(1/3) = 1e5, slope = 1/3 + (2/9)(1e5/(1e5 + 6)) = 5/9 - 1.3e-5.
  EXPECT_NEAR(corrected_emt(kGlass, Z, kFixedPhi, 1.0, 1e22).log_slope, 5.0 / 9.0, 2e-5);
  // At p_x = p_0 Z_c^(1/a) = 10 MPa * 216 the slope is exactly midway (phi const).
  const double px = corrected_emt_crossover_pressure(Z);
  EXPECT_NEAR(px, 10e6 * 216.0, 1e-6 * px);
  EXPECT_NEAR(corrected_emt(kGlass, Z, kFixedPhi, 1.0, px).log_slope, 0.5 * (1.0 / 3.0 + 5.0 / 9.0), 1e-12);
}
