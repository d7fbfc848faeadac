// sc-EMA (scema.h): the effective-medium equations on a case with a closed
// form; one contact number reduces to EMT to 1e-10; the path is
// self-similar and its end satisfies Eq. (44); the result lies within
// the Voigt-Reuss bounds; disorder in Z_i changes K and mu only a little.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.h"
#include "theory/emt.h"
#include "theory/scema.h"

using namespace granpack;
using namespace granpack::theory;

namespace {
const Material kGlass;
// A broad distribution like the paper's at 100 kPa (3 to 10 contacts, peak at 6).
const ContactNumberDistribution kBroad{{3, 0.03}, {4, 0.10}, {5, 0.20}, {6, 0.27},
                                       {7, 0.20}, {8, 0.12}, {9, 0.06}, {10, 0.02}};
}  // namespace

TEST(ScemaSolve, EqualShearModuliHaveAClosedForm) {
  // mu_1 = mu_2 = 3/4: Eq. (40) gives mu* = 3/4; Eq. (39) becomes
  // 1/(K* + 4mu/3) = sum c_i/(K_i + 4mu/3). K = (1, 3), c = (1/2, 1/2):
  // 1/(K* + 1) = 1/4 + 1/8 = 3/8, K* = 5/3. Brent to 1e-15: 1e-13.
  const EffectiveMedium m = scema_solve({0.5, 0.5}, {1.0, 3.0}, {0.75, 0.75});
  EXPECT_NEAR(m.shear, 0.75, 1e-13);
  EXPECT_NEAR(m.bulk, 5.0 / 3.0, 1e-13);
}

TEST(ScemaSolve, ResidualsVanish) {
  const std::vector<double> c{0.2, 0.5, 0.3}, K{1.0, 2.0, 7.0}, mu{0.5, 1.5, 4.0};
  const EffectiveMedium m = scema_solve(c, K, mu);
  const double F = m.shear * (9 * m.bulk + 8 * m.shear) / (6 * (m.bulk + 2 * m.shear));
  double rk = 0, rm = 0;
  for (int i = 0; i < 3; ++i) {
    rk += c[i] * (m.bulk - K[i]) / (K[i] + 4 * m.shear / 3);
    rm += c[i] * (m.shear - mu[i]) / (mu[i] + F);
  }
  EXPECT_NEAR(rk, 0.0, 1e-13);
  EXPECT_NEAR(rm, 0.0, 1e-13);
}

TEST(Scema, SingleContactNumberIsEmt) {
  // One class: every inclusion is the host, e_i = e*, K* = K_i. The only
  // numerical error is the integrated pressure (rk8pd at 1e-13 per step in
  // ln p) and the pressure iteration (1e-12): bound 1e-10.
  for (double alpha : {0.0, 1.0}) {
    const ScemaResult r = scema_at_pressure(kGlass, {{6.0, 1.0}}, 0.64, alpha, 1e5);
    const EmtModuli e = emt_3d(kGlass, {1e5, 0.64, 6.0, alpha});
    EXPECT_NEAR(r.pressure, 1e5, 1e-10 * 1e5);
    EXPECT_NEAR(r.bulk, e.bulk, 1e-10 * e.bulk);
    EXPECT_NEAR(r.shear, e.shear, 1e-10 * e.shear);
    EXPECT_NEAR(r.strain, e.strain, 1e-10 * e.strain);
    EXPECT_NEAR(r.inclusion_strain[0], r.strain, 1e-12 * r.strain);
  }
}

TEST(Scema, PathIsSelfSimilarAndSatisfiesInclusionEquation) {
  const ScemaResult a = scema_at_strain(kGlass, kBroad, 0.64, 1.0, 1e-5);
  const ScemaResult b = scema_at_strain(kGlass, kBroad, 0.64, 1.0, 8e-5);
  // K*, mu* ~ e*^(1/2) and p ~ e*^(3/2) once the affine start (at 1e-40 e*)
  // is forgotten; 1e-9 allows for the ODE tolerance over the path.
  EXPECT_NEAR(b.bulk / a.bulk, std::sqrt(8.0), 1e-9 * std::sqrt(8.0));
  EXPECT_NEAR(b.shear / a.shear, std::sqrt(8.0), 1e-9 * std::sqrt(8.0));
  EXPECT_NEAR(b.pressure / a.pressure, std::pow(8.0, 1.5), 1e-9 * std::pow(8.0, 1.5));
  // On the self-similar path e_i = lambda_i e*, and Eq. (44) gives
  // lambda_i = (K* + 4mu*/3)/(K_i + 4mu*/3) with K_i at e_i.
  const double kb = 0.64 * kGlass.k_n() / (12.0 * 3.14159265358979323846);
  for (std::size_t i = 0; i < b.distribution.size(); ++i) {
    const double Ki = kb * b.distribution[i].Z * std::sqrt(b.inclusion_strain[i]);
    const double lambda = (b.bulk + 4 * b.shear / 3) / (Ki + 4 * b.shear / 3);
    EXPECT_NEAR(b.inclusion_strain[i] / b.strain, lambda, 1e-9) << i;
    // More contacts, stiffer inclusion, smaller strain.
    if (i > 0) {
      EXPECT_LT(b.inclusion_strain[i], b.inclusion_strain[i - 1]);
    }
  }
  // p = int 3 K* de* = 2 K* e* on the self-similar path.
  EXPECT_NEAR(b.pressure, 2.0 * b.bulk * b.strain, 1e-9 * b.pressure);
}

TEST(Scema, WithinVoigtReussBoundsAndCloseToEmt) {
  const ScemaResult r = scema_at_pressure(kGlass, kBroad, 0.64, 0.0, 1e5);
  const double kb = 0.64 * kGlass.k_n() / (12.0 * 3.14159265358979323846);
  double voigt = 0, reuss = 0;
  for (std::size_t i = 0; i < r.distribution.size(); ++i) {
    const double Ki = kb * r.distribution[i].Z * std::sqrt(r.inclusion_strain[i]);
    voigt += r.distribution[i].fraction * Ki;
    reuss += r.distribution[i].fraction / Ki;
  }
  EXPECT_LE(r.bulk, voigt);
  EXPECT_GE(r.bulk, 1.0 / reuss);
  // The paper's point: disorder in Z_i alone changes the moduli by a few
  // percent at the same strain (its 15.8/16.2 and 9.5/9.7). We only require
  // less than 10 % and no increase (EMT at the same strain and mean Z is the
  // Voigt average of the classes at uniform strain).
  const double rk = r.bulk / r.emt_same_strain.bulk, rm = r.shear / r.emt_same_strain.shear;
  EXPECT_LT(rk, 1.0);
  EXPECT_GT(rk, 0.9);
  EXPECT_LT(rm, 1.0);
  EXPECT_GT(rm, 0.9);
  EXPECT_NEAR(r.mean_Z, 6.21, 1e-12);  // sum c_i Z_i of kBroad: 0.09+0.4+1+1.62+1.4+0.96+0.54+0.2
}

// 2D (disks): the same checks on the 2D equations (docs/theory.md "sc-EMA
// in 2D"), with 4mu/3 -> mu, F* = mu K/(K + 2mu), p = int 2 K de.
TEST(ScemaSolve, TwoDimensionalEqualShearModuliHaveAClosedForm) {
  // mu_i = 1: mu* = 1; 1/(K* + mu) = sum c_i/(K_i + mu) = 1/4 + 1/8, K* = 5/3.
  const EffectiveMedium m = scema_solve({0.5, 0.5}, {1.0, 3.0}, {1.0, 1.0}, 2);
  EXPECT_NEAR(m.shear, 1.0, 1e-13);
  EXPECT_NEAR(m.bulk, 5.0 / 3.0, 1e-13);
}

TEST(ScemaSolve, TwoDimensionalResidualsVanish) {
  const std::vector<double> c{0.2, 0.5, 0.3}, K{1.0, 2.0, 7.0}, mu{0.5, 1.5, 4.0};
  const EffectiveMedium m = scema_solve(c, K, mu, 2);
  const double F = m.shear * m.bulk / (m.bulk + 2 * m.shear);
  double rk = 0, rm = 0;
  for (int i = 0; i < 3; ++i) {
    rk += c[i] * (m.bulk - K[i]) / (K[i] + m.shear);
    rm += c[i] * (m.shear - mu[i]) / (mu[i] + F);
  }
  EXPECT_NEAR(rk, 0.0, 1e-13);
  EXPECT_NEAR(rm, 0.0, 1e-13);
}

TEST(Scema, TwoDimensionalSingleContactNumberIsTheTwoDimensionalEmt) {
  // Bound as in 3D: 1e-10 (integrated pressure and pressure iteration).
  const EmtGeometry plane{2, 1e-4};
  for (double alpha : {0.0, 1.0}) {
    const ScemaResult r = scema_at_pressure(kGlass, {{4.0, 1.0}}, 0.84, alpha, 20.0, plane);
    const EmtModuli e = emt_2d(kGlass, {20.0, 0.84, 4.0, alpha}, 1e-4);
    EXPECT_EQ(r.dim, 2);
    EXPECT_NEAR(r.pressure, 20.0, 1e-10 * 20.0);
    EXPECT_NEAR(r.bulk, e.bulk, 1e-10 * e.bulk);
    EXPECT_NEAR(r.shear, e.shear, 1e-10 * e.shear);
    EXPECT_NEAR(r.strain, e.strain, 1e-10 * e.strain);
  }
}

TEST(Scema, TwoDimensionalPathSatisfiesTheDiskInclusionEquation) {
  const EmtGeometry plane{2, 1e-4};
  const ContactNumberDistribution d{{3, 0.2}, {4, 0.5}, {5, 0.2}, {6, 0.1}};
  const ScemaResult b = scema_at_strain(kGlass, d, 0.84, 1.0, 1e-4, plane);
  const double kb = emt_coefficients(kGlass, plane, 0.84, 1.0).bulk;
  for (std::size_t i = 0; i < b.distribution.size(); ++i) {
    const double Ki = kb * b.distribution[i].Z * std::sqrt(b.inclusion_strain[i]);
    EXPECT_NEAR(b.inclusion_strain[i] / b.strain, (b.bulk + b.shear) / (Ki + b.shear), 1e-9) << i;
  }
  // p = int 2 K* de* = (4/3) K* e* on the self-similar path; 1e-9 as in 3D.
  EXPECT_NEAR(b.pressure, 4.0 / 3.0 * b.bulk * b.strain, 1e-9 * b.pressure);
  EXPECT_LT(b.bulk, b.emt_same_strain.bulk);
  EXPECT_GT(b.bulk, 0.9 * b.emt_same_strain.bulk);
}

TEST(Scema, RejectsBadDistributions) {
  EXPECT_THROW(scema_at_pressure(kGlass, {}, 0.64, 1.0, 1e5), InputError);
  EXPECT_THROW(scema_at_pressure(kGlass, {{0.0, 1.0}}, 0.64, 1.0, 1e5), InputError);
  EXPECT_THROW(scema_at_pressure(kGlass, {{6.0, -0.1}, {7.0, 1.0}}, 0.64, 1.0, 1e5), InputError);
}
