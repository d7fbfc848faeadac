// EMT (emt.h): hand values, the closed forms of Eqs. (17) and (18), the
// misprinted Poisson formula, K = dp/d(volumetric strain), and the 2D EMT
// against a direct average over in-plane contact directions.
#include <gtest/gtest.h>

#include <cmath>

#include "core/types.h"
#include "theory/emt.h"
#include "theory/isotropic.h"

using namespace granpack;
using namespace granpack::theory;

namespace {

const Material kGlass;                       // mu_g = 29 GPa, nu_g = 0.2
constexpr double kKn = 145e9;                // 4 * 29e9 / 0.8, exact
constexpr double kKt = 8.0 * 29e9 / 1.8;     // 128.888...e9
constexpr double kTight = 1e-14;             // a few ulps: same arithmetic, other order

}  // namespace

TEST(Emt3d, HandValuesAtPerfectCubes) {
  ASSERT_DOUBLE_EQ(kGlass.k_n(), kKn);
  // phi Z = 0.5 * 2 = 1 and 6 pi p / k_n = 1e-9, so both powers are exact:
  // K = k_n / (12 pi) * 1 * 1e-3, mu(alpha = 1) = (k_n + 1.5 k_t) / (20 pi) * 1e-3.
  const double p1 = 1e-9 * kKn / (6.0 * kPi);
  EmtModuli m = emt_3d(kGlass, {p1, 0.5, 2.0, 1.0});
  EXPECT_NEAR(m.bulk, kKn * 1e-3 / (12.0 * kPi), kTight * m.bulk);
  EXPECT_NEAR(m.shear, (kKn + 1.5 * kKt) * 1e-3 / (20.0 * kPi), kTight * m.shear);
  // The strain behind p: (6 pi p / (phi Z k_n))^(2/3) = (1e-9)^(2/3) = 1e-6.
  EXPECT_NEAR(m.strain, 1e-6, 1e-6 * kTight);
  // phi Z = 0.64 * 12.5 = 8 -> (phi Z)^(2/3) = 4; 6 pi p / k_n = 8e-9 -> cube root 2e-3;
  // alpha = 0.5 (Eq. (14) with k_t -> alpha k_t): mu = (k_n + 0.75 k_t) / (20 pi) * 8e-3.
  const double p2 = 8e-9 * kKn / (6.0 * kPi);
  m = emt_3d(kGlass, {p2, 0.64, 12.5, 0.5});
  EXPECT_NEAR(m.bulk, kKn * 8e-3 / (12.0 * kPi), 1e-13 * m.bulk);
  EXPECT_NEAR(m.shear, (kKn + 0.75 * kKt) * 8e-3 / (20.0 * kPi), 1e-13 * m.shear);
  // alpha = 0 is Eq. (13): mu = k_n / (20 pi) * 8e-3.
  m = emt_3d(kGlass, {p2, 0.64, 12.5, 0.0});
  EXPECT_NEAR(m.shear, kKn * 8e-3 / (20.0 * kPi), 1e-13 * m.shear);
}

TEST(Emt3d, HandValuesAtOneHundredKilopascal) {
  // p = 100 kPa, phi = 0.64, Z = 6.14 (the paper's Z at 100 kPa), glass.
  // Computed with Python's math module from Eqs. (12), (14), (13):
  //   kn/(12 pi) (phi Z)^(2/3) (6 pi p/kn)^(1/3) = 225206102.11998412
  //   (kn + 1.5 kt)/(20 pi) ...                 = 315288542.96797776
  //   kn/(20 pi) ...                            = 135123661.27199048
  // Tolerance 1e-12: pow vs cbrt and Python's ** differ by a few ulps.
  EmtModuli m = emt_3d(kGlass, {1e5, 0.64, 6.14, 1.0});
  EXPECT_NEAR(m.bulk, 225206102.11998412, 1e-12 * m.bulk);
  EXPECT_NEAR(m.shear, 315288542.96797776, 1e-12 * m.shear);
  m = emt_3d(kGlass, {1e5, 0.64, 6.14, 0.0});
  EXPECT_NEAR(m.shear, 135123661.27199048, 1e-12 * m.shear);
}

TEST(Emt3d, RatioAndPoissonClosedForms) {
  // Eq. (17): K/mu = 5(2 - nu)/(3(5 - 4 nu)); nu_g = 0.2: 9 / 12.6 = 0.714285...
  // Eq. (18) (standard relation): nu/(2(5 - 3 nu)); nu_g = 0.2: 0.2 / 8.8 = 0.022727...
  EXPECT_NEAR(emt_k_over_mu_3d(0.2), 9.0 / 12.6, kTight);
  EXPECT_NEAR(emt_poisson_3d(0.2), 0.2 / 8.8, kTight);
  for (double nu : {-0.5, 0.0, 0.1, 0.2, 0.3, 0.45}) {
    Material m;
    m.poisson = nu;
    const EmtModuli e = emt_3d(m, {1e6, 0.63, 6.0, 1.0});
    // Both sides are short expressions of the same numbers: 1e-13 relative.
    EXPECT_NEAR(e.bulk / e.shear, 5.0 * (2.0 - nu) / (3.0 * (5.0 - 4.0 * nu)), 1e-13) << nu;
    EXPECT_NEAR(poisson_ratio_3d(e.bulk, e.shear), nu / (2.0 * (5.0 - 3.0 * nu)), 1e-13) << nu;
    EXPECT_NEAR(emt_k_over_mu_3d(nu), e.bulk / e.shear, 1e-13) << nu;
    // General alpha: 5 k_n / (3 (k_n + 1.5 alpha k_t)).
    const EmtModuli h = emt_3d(m, {1e6, 0.63, 6.0, 0.3});
    EXPECT_NEAR(emt_k_over_mu_3d(nu, 0.3), h.bulk / h.shear, 1e-13) << nu;
  }
}

TEST(Isotropic, PoissonMisprintShowsThePapersNumber) {
  // K/mu = 1.05 (the paper's simulations). Standard: (3.15 - 2)/(2 * 4.15) = 0.138554...
  // As printed, "K - mu/3": (1.05 - 2/3)/(2 (1.05 - 1/3)) = 0.383333/1.433333 = 0.267442...
  EXPECT_NEAR(poisson_ratio_3d(1.05, 1.0), 1.15 / 8.3, kTight);
  EXPECT_NEAR(poisson_ratio_3d_as_printed(1.05, 1.0), (1.05 - 2.0 / 3.0) / (2.0 * (1.05 - 1.0 / 3.0)), kTight);
  EXPECT_GT(poisson_ratio_3d_as_printed(1.05, 1.0), 0.26);
  EXPECT_LT(poisson_ratio_3d(1.05, 1.0), 0.15);
  // 2D: (K - mu)/(K + mu); K = 3, mu = 1: 0.5.
  EXPECT_NEAR(poisson_ratio_2d(3.0, 1.0), 0.5, kTight);
}

TEST(Emt3d, BulkIsDerivativeOfPressureWrtVolumetricStrain) {
  // K = dp/d(3e), e the static compressive strain: central difference of
  // p(e) = phi Z k_n e^(3/2)/(6 pi); relative step 1e-5 gives truncation
  // ~ (1e-5)^2 / 8 and rounding ~ 1e-16 / 1e-5, both below 1e-9.
  for (double e : {1e-6, 1e-4, 1e-2}) {
    const double h = 1e-5 * e;
    const double dpde = (emt_pressure(kGlass, {}, 0.64, 6.0, e + h) - emt_pressure(kGlass, {}, 0.64, 6.0, e - h)) / (2 * h);
    const EmtModuli m = emt_at_strain(kGlass, {}, 0.64, 6.0, 1.0, e);
    EXPECT_NEAR(m.bulk, dpde / 3.0, 1e-9 * m.bulk) << e;
    // And the pressure form agrees with the strain form.
    const EmtModuli q = emt_3d(kGlass, {emt_pressure(kGlass, {}, 0.64, 6.0, e), 0.64, 6.0, 1.0});
    EXPECT_NEAR(q.bulk, m.bulk, 1e-13 * m.bulk);
    EXPECT_NEAR(q.shear, m.shear, 1e-13 * m.shear);
    EXPECT_NEAR(q.strain, e, 1e-13 * e);
  }
}

TEST(Emt2d, HandValuesAndClosedForms) {
  // phi Z = 1, 3 pi p / (k_n R) = 1e-9: K = k_n R/(4 pi) 1e-3, mu = (k_n + alpha k_t) R/(8 pi) 1e-3.
  const double R = 1e-4;
  const double p = 1e-9 * kKn * R / (3.0 * kPi);
  const EmtModuli m = emt_2d(kGlass, {p, 0.5, 2.0, 1.0}, R);
  EXPECT_NEAR(m.bulk, kKn * R * 1e-3 / (4.0 * kPi), kTight * m.bulk);
  EXPECT_NEAR(m.shear, (kKn + kKt) * R * 1e-3 / (8.0 * kPi), kTight * m.shear);
  // K/mu = 2(2 - nu)/(4 - 3 nu) = 3.6/3.4 and nu_2D = nu/(8 - 5 nu) = 0.2/7 at nu = 0.2.
  EXPECT_NEAR(m.bulk / m.shear, 3.6 / 3.4, 1e-13);
  EXPECT_NEAR(emt_k_over_mu_2d(0.2), 3.6 / 3.4, kTight);
  EXPECT_NEAR(poisson_ratio_2d(m.bulk, m.shear), 0.2 / 7.0, 1e-13);
  EXPECT_NEAR(emt_poisson_2d(0.2), 0.2 / 7.0, kTight);
}

TEST(Emt2d, AgreesWithDirectInPlaneAverage) {
  // Independent of the derivation in docs/theory.md: sum the affine contact
  // force increments over M equally spaced in-plane directions (exact for
  // the degree-4 trigonometric moments once M >= 5) and form the 2D stress
  // increment sigma_ij = (contacts per area) <d_i f_j>.
  const double R = 1e-4, phi = 0.8, Z = 4.2, alpha = 0.7, p = 2e3;  // p in Pa m
  const EmtModuli emt = emt_2d(kGlass, {p, phi, Z, alpha}, R);
  const double xi = R * emt.strain;
  const double kN = 0.5 * kKn * std::sqrt(R * xi), kT = alpha * 0.5 * kKt * std::sqrt(R * xi);
  const double per_area = Z * phi / (2.0 * kPi * R * R);
  auto stress = [&](const Mat3& eps) {
    Mat3 s = Mat3::Zero();
    const int M = 12;
    for (int k = 0; k < M; ++k) {
      const double t = 2.0 * kPi * k / M;
      const Vec3 n(std::cos(t), std::sin(t), 0.0);
      const Vec3 d = 2.0 * R * n, u = eps * d;
      const Vec3 f = kN * n * n.dot(u) + kT * (u - n * n.dot(u));
      s += d * f.transpose() / M;
    }
    return (per_area * s).eval();
  };
  const double g = 1e-7;
  Mat3 compress = Mat3::Zero();
  compress(0, 0) = compress(1, 1) = g;
  const Mat3 sc = stress(compress);
  EXPECT_NEAR(0.5 * (sc(0, 0) + sc(1, 1)) / (2.0 * g), emt.bulk, 1e-12 * emt.bulk);  // p = K eps_kk
  Mat3 shear = Mat3::Zero();
  shear(0, 1) = shear(1, 0) = g;
  EXPECT_NEAR(stress(shear)(0, 1) / (2.0 * g), emt.shear, 1e-12 * emt.shear);  // sigma_12 = 2 mu eps_12
}
