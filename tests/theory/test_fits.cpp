// Fits (fits.h): the scaling exponent over a window with its uncertainty,
// local log slopes, and the Z(p) / phi(p) offset power law.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "theory/fits.h"

using namespace granpack::theory;

namespace {
constexpr double kKn = 145e9;
std::vector<double> logspace(double lo, double hi, int n) {
  std::vector<double> out;
  for (int k = 0; k < n; ++k) out.push_back(lo * std::pow(hi / lo, k / (n - 1.0)));
  return out;
}
}  // namespace

TEST(ScalingFit, RecoversExponentInsideTheWindowOnly) {
  // mu = k_n 0.3 (p/k_n)^(2/3) for p <= 1 MPa, steeper (^0.9) above: the
  // window [1e3, 1e6] Pa sees only the first law. Exact data: 1e-10.
  const auto p = logspace(1e3, 1e8, 21);
  std::vector<double> mu;
  for (double x : p)
    mu.push_back(x <= 1e6 ? kKn * 0.3 * std::pow(x / kKn, 2.0 / 3.0)
                          : kKn * 0.3 * std::pow(1e6 / kKn, 2.0 / 3.0) * std::pow(x / 1e6, 0.9));
  const ScalingFit f = fit_scaling_exponent(p, mu, kKn, 1e3, 1e6 * 1.0000001);
  EXPECT_EQ(f.points, 13u);  // 1e3 ... 1e6 at 4 points per decade
  EXPECT_NEAR(f.eta, 2.0 / 3.0, 1e-10);
  EXPECT_NEAR(f.amplitude, 0.3, 1e-9);
  EXPECT_LT(f.sigma_eta, 1e-10);
  const ScalingFit all = fit_scaling_exponent(p, mu, kKn, 1e3, 1e8);
  EXPECT_GT(all.eta, 0.7);
  EXPECT_GT(all.sigma_eta, 1e-3);
}

TEST(ScalingFit, UncertaintyIsTheTextbookOne) {
  // Scatter +-0.05 in ln mu: sigma_eta^2 = [sum r^2 / (n - 2)] / sum (x - xbar)^2,
  // recomputed here from the fitted line.
  const auto p = logspace(1e4, 1e7, 10);
  std::vector<double> mu, x, y;
  for (std::size_t k = 0; k < p.size(); ++k) {
    mu.push_back(kKn * 2.0 * std::pow(p[k] / kKn, 0.5) * std::exp(k % 2 ? 0.05 : -0.05));
    x.push_back(std::log(p[k] / kKn));
    y.push_back(std::log(mu.back() / kKn));
  }
  const ScalingFit f = fit_scaling_exponent(p, mu, kKn, 1e4, 1e7);
  double xbar = 0, sxx = 0, ss = 0;
  for (double v : x) xbar += v / static_cast<double>(x.size());
  for (double v : x) sxx += (v - xbar) * (v - xbar);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double r = y[k] - (std::log(f.amplitude) + f.eta * x[k]);
    ss += r * r;
  }
  EXPECT_NEAR(f.sigma_eta, std::sqrt(ss / static_cast<double>(x.size() - 2) / sxx), 1e-12);
  EXPECT_NEAR(f.eta, 0.5, 3 * f.sigma_eta);
}

TEST(LocalLogSlopes, ExactOnPowerLawsAndSecondOrderOtherwise) {
  const auto x = logspace(1e3, 1e9, 7);
  std::vector<double> y;
  for (double v : x) y.push_back(4.0 * std::pow(v, 0.4));
  for (double s : local_log_slopes(x, y)) EXPECT_NEAR(s, 0.4, 1e-12);  // three-point rule is exact on lines
  // y = u^(1/3)(1 + u/1e7): d ln y / d ln u = 1/3 + (u/1e7)/(1 + u/1e7). Grid
  // ratio 1.02 (h = 0.0198): error ~ h^2/6 |f'''| < 1e-4 * 0.1.
  const auto u = logspace(1e5, 1e9, 466);
  std::vector<double> w;
  for (double v : u) w.push_back(std::cbrt(v) * (1 + v / 1e7));
  const auto s = local_log_slopes(u, w);
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double t = u[k] / 1e7;
    EXPECT_NEAR(s[k], 1.0 / 3.0 + t / (1 + t), 1e-4) << u[k];
  }
}

TEST(OffsetPowerLawFit, RecoversEquationZ) {
  // Z = 6 + (p / 10 MPa)^0.3 sampled from 10 kPa to 1 GPa, no noise,
  // starting from the default guess: 1e-6 relative.
  const auto p = logspace(1e4, 1e9, 12);
  std::vector<double> z;
  for (double v : p) z.push_back(6.0 + std::pow(v / 1e7, 0.3));
  const OffsetPowerLawFit f = fit_offset_power_law(p, z);
  EXPECT_TRUE(f.converged);
  EXPECT_NEAR(f.law.offset, 6.0, 1e-6 * 6);
  EXPECT_NEAR(f.law.scale, 1e7, 1e-6 * 1e7);
  EXPECT_NEAR(f.law.exponent, 0.3, 1e-6 * 0.3);
  // With +-1 % noise the parameters come with honest, non-zero errors.
  for (std::size_t k = 0; k < z.size(); ++k) z[k] += k % 2 ? 0.06 : -0.06;
  const OffsetPowerLawFit g = fit_offset_power_law(p, z);
  EXPECT_GT(g.sigma_exponent, 1e-4);
  EXPECT_NEAR(g.law.exponent, 0.3, 4 * g.sigma_exponent);
}
