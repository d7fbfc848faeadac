// Gap-distribution EMT (gap_emt.h): a_1 = 0 is the EMT; K = dp/d(vol strain)
// by finite differences to 1e-8; Z(eps); the a_1 fit recovers a known a_1.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/types.h"
#include "theory/emt.h"
#include "theory/gap_emt.h"

using namespace granpack;
using namespace granpack::theory;

namespace {
const Material kGlass;
}

TEST(GapEmt, ZeroA1IsEmt) {
  const GapEmt gap{6.0, 0.0, 0.64, 0.4, {}};
  for (double e : {1e-7, 1e-5, 1e-3}) {
    const EmtModuli emt = emt_at_strain(kGlass, {}, 0.64, 6.0, 0.4, e);
    // Same formulas written twice: 1e-14.
    EXPECT_NEAR(gap_pressure(kGlass, gap, -e), emt_pressure(kGlass, {}, 0.64, 6.0, e), 1e-14 * emt.bulk * e);
    EXPECT_NEAR(gap_bulk(kGlass, gap, -e), emt.bulk, 1e-14 * emt.bulk);
    EXPECT_NEAR(gap_shear(kGlass, gap, -e), emt.shear, 1e-14 * emt.shear);
    EXPECT_DOUBLE_EQ(gap_coordination(gap, -e), 6.0);
  }
  // And at a given pressure the strain and K are the EMT's.
  const EmtModuli at_p = emt_3d(kGlass, {1e5, 0.64, 6.0, 0.4});
  const double eps = gap_strain_at_pressure(kGlass, gap, 1e5);
  EXPECT_NEAR(-eps, at_p.strain, 1e-13 * at_p.strain);
  EXPECT_NEAR(gap_bulk(kGlass, gap, eps), at_p.bulk, 1e-12 * at_p.bulk);
}

TEST(GapEmt, HandValue) {
  // Z_c = 6, a_1 R = 1e3, phi = 0.5, e = 1e-4 (e^(1/2) = 1e-2, e^(3/2) = 1e-6, e^(5/2) = 1e-10):
  //   p = 0.5 k_n/(6 pi) [6e-6 + 0.4 * 1e3 * 1e-10] = 0.5 k_n/(6 pi) * 6.04e-6
  //   K = 0.5 k_n/(12 pi) [6e-2 + (2/3) * 1e3 * 1e-6] = 0.5 k_n/(12 pi) * 0.0606666...
  //   Z = 6 + 1e3 * 1e-4 = 6.1
  const GapEmt gap{6.0, 1e3, 0.5, 1.0, {}};
  const double kn = 145e9;
  EXPECT_NEAR(gap_pressure(kGlass, gap, -1e-4), 0.5 * kn / (6 * kPi) * 6.04e-6, 1e-13 * 2.3e4);
  EXPECT_NEAR(gap_bulk(kGlass, gap, -1e-4), 0.5 * kn / (12 * kPi) * (0.06 + 2e-3 / 3), 1e-13 * 1.2e8);
  EXPECT_NEAR(gap_coordination(gap, -1e-4), 6.1, 1e-14);
}

TEST(GapEmt, TwoDimensionalZeroA1IsTheTwoDimensionalEmtAndKIsDpOverD2e) {
  const EmtGeometry plane{2, 1e-4};
  const GapEmt flat{4.0, 0.0, 0.84, 1.0, plane};
  const EmtModuli at_p = emt_2d(kGlass, {20.0, 0.84, 4.0, 1.0}, 1e-4);
  const double eps = gap_strain_at_pressure(kGlass, flat, 20.0);
  EXPECT_NEAR(-eps, at_p.strain, 1e-13 * at_p.strain);
  EXPECT_NEAR(gap_bulk(kGlass, flat, eps), at_p.bulk, 1e-12 * at_p.bulk);
  EXPECT_NEAR(gap_shear(kGlass, flat, eps), at_p.shear, 1e-12 * at_p.shear);
  // K = dp/d(2e) with gaps: central difference as in 3D, 1e-8.
  const GapEmt gap{4.0, 5e3, 0.84, 1.0, plane};
  for (double e : {1e-6, 1e-4, 1e-3}) {
    const double h = 1e-5 * e;
    const double dp = gap_pressure(kGlass, gap, -(e + h)) - gap_pressure(kGlass, gap, -(e - h));
    const double K = gap_bulk(kGlass, gap, -e);
    EXPECT_NEAR(K, dp / (2 * h) / 2.0, 1e-8 * K) << e;
  }
}

TEST(GapEmt, BulkIsDerivativeOfPressure) {
  // K = dp/d(-3 eps). Central difference with relative step 1e-5:
  // truncation (h/e)^2 * O(1) ~ 1e-10, rounding 1e-16 / 1e-5 ~ 1e-11,
  // so 1e-8 relative holds with margin.
  for (double a1R : {0.0, 50.0, 5e3}) {
    const GapEmt gap{6.0, a1R, 0.63, 1.0, {}};
    for (double e : {1e-6, 1e-4, 1e-3}) {
      const double h = 1e-5 * e;
      const double dp = gap_pressure(kGlass, gap, -(e + h)) - gap_pressure(kGlass, gap, -(e - h));
      const double K = gap_bulk(kGlass, gap, -e);
      EXPECT_NEAR(K, dp / (2 * h) / 3.0, 1e-8 * K) << a1R << " " << e;
    }
  }
}

TEST(GapEmt, StrainAtPressureInvertsPressure) {
  const GapEmt gap{6.0, 3e3, 0.63, 1.0, {}};
  for (double p : {1e3, 1e5, 1e7, 1e9}) {
    const double eps = gap_strain_at_pressure(kGlass, gap, p);
    EXPECT_NEAR(gap_pressure(kGlass, gap, eps), p, 1e-12 * p) << p;  // Brent to 1e-15 in ln(-eps)
    // More contacts at larger strain: below the a_1 = 0 strain.
    EXPECT_LT(-eps, emt_3d(kGlass, {p, 0.63, 6.0, 1.0}).strain);
  }
}

TEST(GapEmt, FitRecoversA1) {
  const GapEmt truth{6.0, 2e3, 0.63, 1.0, {}};
  std::vector<double> p, K;
  for (double pk : {1e4, 3e4, 1e5, 3e5, 1e6, 3e6, 1e7}) {
    p.push_back(pk);
    K.push_back(gap_bulk(kGlass, truth, gap_strain_at_pressure(kGlass, truth, pk)));
  }
  GapEmt start = truth;
  start.a1R = 0.0;
  const GapFit exact = fit_gap_a1(kGlass, start, p, K, 100.0);
  EXPECT_TRUE(exact.converged);
  // Noise-free data: the optimum is the truth, to the fit's xtol (1e-12)
  // times the finite-difference Jacobian's accuracy; 1e-6 relative is safe.
  EXPECT_NEAR(exact.a1R, 2e3, 1e-6 * 2e3);
  EXPECT_LT(exact.sigma_a1R, 1e-3 * 2e3);
  // +-2 % alternating noise: the estimate moves but stays within 4 sigma and
  // the uncertainty is no longer negligible.
  for (std::size_t k = 0; k < K.size(); ++k) K[k] *= 1.0 + (k % 2 ? 0.02 : -0.02);
  const GapFit noisy = fit_gap_a1(kGlass, start, p, K, 100.0);
  EXPECT_TRUE(noisy.converged);
  EXPECT_GT(noisy.sigma_a1R, 1.0);
  EXPECT_LT(std::abs(noisy.a1R - 2e3), 4.0 * noisy.sigma_a1R);
}
