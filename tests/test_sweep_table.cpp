// workflow/sweep_table.h: mean and standard error by hand, grouping of runs,
// and the fits Z_c + (p/p0)^a recovering known parameters from synthetic
// data within the uncertainties they report.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "workflow/sweep_table.h"

namespace granpack {
namespace {

SweepRun run(int dim, bool frictional, double p_target, std::uint64_t seed, double z, bool converged = true) {
  SweepRun r;
  r.name = "r";
  r.dim = dim;
  r.frictional = frictional;
  r.p_target = p_target;
  r.seed = seed;
  r.converged = converged;
  r.measured = true;
  r.p = p_target * (1.0 + 1e-4 * static_cast<double>(seed));
  r.Z = r.Z_nonrattler = z;
  r.phi = 0.64;
  r.wall_s = 2.0;
  return r;
}

std::vector<double> log_spaced(double lo, double hi, int n) {
  std::vector<double> p;
  for (int k = 0; k < n; ++k) p.push_back(lo * std::pow(hi / lo, k / static_cast<double>(n - 1)));
  return p;
}

TEST(MeanSE, ByHand) {
  // {1, 2, 3, 4}: mean 5/2, s^2 = (9/4 + 1/4 + 1/4 + 9/4) / 3 = 5/3, SE = sqrt(5/3 / 4).
  const theory::MeanSE s = theory::mean_and_standard_error({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.standard_error, std::sqrt(5.0 / 12.0));
  // Two values a, b: SE = |a - b| / 2.
  EXPECT_NEAR(theory::mean_and_standard_error({6.0, 6.4}).standard_error, 0.2, 1e-14);
  const theory::MeanSE one = theory::mean_and_standard_error({7.0});
  EXPECT_DOUBLE_EQ(one.mean, 7.0);
  EXPECT_TRUE(std::isnan(one.standard_error));
  const theory::MeanSE none = theory::mean_and_standard_error({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(AggregateRuns, GroupsSortsAndLeavesOutFailedRuns) {
  std::vector<SweepRun> runs = {run(3, false, 1e6, 1, 7.0), run(3, false, 1e4, 1, 6.1), run(3, false, 1e4, 2, 6.3),
                                run(3, false, 1e4, 3, 99.0, false), run(2, false, 1e4, 1, 4.2), run(3, true, 1e4, 1, 4.5)};
  runs[3].note = "exit 1";
  const auto rows = aggregate_runs(runs);
  ASSERT_EQ(rows.size(), 4u);
  // Sorted by dim, friction, p_target.
  EXPECT_EQ(rows[0].dim, 2);
  EXPECT_EQ(rows[1].dim, 3);
  EXPECT_FALSE(rows[1].frictional);
  EXPECT_DOUBLE_EQ(rows[1].p_target, 1e4);
  EXPECT_DOUBLE_EQ(rows[2].p_target, 1e6);
  EXPECT_TRUE(rows[3].frictional);
  // The unconverged seed counts as a run, not in the statistics.
  EXPECT_EQ(rows[1].runs, 3u);
  EXPECT_EQ(rows[1].converged, 2u);
  EXPECT_DOUBLE_EQ(rows[1].Z_nonrattler.mean, 6.2);
  EXPECT_NEAR(rows[1].Z_nonrattler.standard_error, 0.1, 1e-12);
  EXPECT_NEAR(rows[1].p.mean, 1e4 * (1.0 + 1.5e-4), 1e-8);
  EXPECT_EQ(rows[2].converged, 1u);
  EXPECT_TRUE(std::isnan(rows[2].Z.standard_error));
}

TEST(FitCurve, RecoversExactParameters) {
  const theory::OffsetPowerLaw law{6.0, 10e6, 0.30};
  const auto p = log_spaced(1e4, 1e8, 6);
  std::vector<double> y, se;
  for (double x : p) {
    y.push_back(law(x));
    se.push_back(0.01);
  }
  const theory::CurveFit c = theory::fit_curve(p, y, se, 0.3);
  ASSERT_TRUE(c.fitted) << c.note;
  EXPECT_TRUE(c.weighted);
  EXPECT_EQ(c.dof, 3u);
  EXPECT_NEAR(c.fit.law.offset, 6.0, 1e-6);
  EXPECT_NEAR(c.fit.law.scale / 10e6, 1.0, 1e-5);
  EXPECT_NEAR(c.fit.law.exponent, 0.30, 1e-7);
}

TEST(FitCurve, NoisyDataWithinReportedUncertainty) {
  // Synthetic Z(p) and phi(p) with Gaussian noise of known size; the
  // weighted fit must land within 3 reported sigma of the truth, and over
  // many realisations the 1-sigma intervals must cover the truth about 68 %
  // of the time (t-distribution with 5 dof: 64 %) and chi2/dof average 1.
  const theory::OffsetPowerLaw z_law{6.0, 10e6, 0.30}, phi_law{0.63, 14e9, 0.62};
  const auto p = log_spaced(1e4, 1e8, 8);
  std::mt19937_64 rng(12345);
  std::normal_distribution<double> gauss(0.0, 1.0);
  int trials = 0, covered_a = 0, covered_zc = 0;
  double chi2_per_dof = 0.0;
  for (int t = 0; t < 200; ++t) {
    for (int which = 0; which < 2; ++which) {
      const theory::OffsetPowerLaw& law = which == 0 ? z_law : phi_law;
      const double sigma = which == 0 ? 0.02 : 2e-4;
      std::vector<double> y, se;
      for (double x : p) {
        y.push_back(law(x) + sigma * gauss(rng));
        se.push_back(sigma);
      }
      const theory::CurveFit c = theory::fit_curve(p, y, se, law.exponent);
      ASSERT_TRUE(c.fitted) << c.note;
      ASSERT_TRUE(c.weighted);
      ASSERT_TRUE(std::isfinite(c.fit.sigma_exponent));
      if (t == 0) {
        EXPECT_LT(std::abs(c.fit.law.offset - law.offset), 3.0 * c.fit.sigma_offset);
        EXPECT_LT(std::abs(c.fit.law.exponent - law.exponent), 3.0 * c.fit.sigma_exponent);
        EXPECT_LT(std::abs(std::log(c.fit.law.scale / law.scale)), 3.0 * c.fit.sigma_scale / c.fit.law.scale);
      }
      chi2_per_dof += c.chi2_per_dof;
      if (which == 0) {
        ++trials;
        covered_a += std::abs(c.fit.law.exponent - law.exponent) < c.fit.sigma_exponent;
        covered_zc += std::abs(c.fit.law.offset - law.offset) < c.fit.sigma_offset;
      }
    }
  }
  EXPECT_EQ(trials, 200);
  EXPECT_NEAR(chi2_per_dof / 400.0, 1.0, 0.1);  // the weights are the true errors
  EXPECT_GT(covered_a, 100);   // 50 %
  EXPECT_LT(covered_a, 170);   // 85 %
  EXPECT_GT(covered_zc, 100);
  EXPECT_LT(covered_zc, 170);
}

TEST(FitCurve, ThreePointsInterpolateWithoutUncertainty) {
  const theory::OffsetPowerLaw law{6.0, 10e6, 0.30};
  const std::vector<double> p = {1e4, 1e6, 1e8};
  std::vector<double> y;
  for (double x : p) y.push_back(law(x));
  const theory::CurveFit c = theory::fit_curve(p, y, {}, 0.3);  // no standard errors: unweighted
  ASSERT_TRUE(c.fitted) << c.note;
  EXPECT_FALSE(c.weighted);
  EXPECT_EQ(c.dof, 0u);
  EXPECT_NEAR(c.fit.law.offset, 6.0, 1e-5);
  EXPECT_NEAR(c.fit.law.exponent, 0.30, 1e-5);
  EXPECT_TRUE(std::isnan(c.fit.sigma_exponent));
  EXPECT_NE(c.note.find("no uncertainty"), std::string::npos);
}

TEST(FitCurve, PointWithoutStandardErrorGetsTheLargest) {
  const theory::OffsetPowerLaw law{0.63, 14e9, 0.62};
  const auto p = log_spaced(1e4, 1e8, 5);
  std::vector<double> y, se;
  for (std::size_t k = 0; k < p.size(); ++k) {
    y.push_back(law(p[k]) + (k % 2 == 0 ? 1e-4 : -1e-4));
    se.push_back(k == 0 ? std::nan("") : 1e-4 * static_cast<double>(k));
  }
  const theory::CurveFit c = theory::fit_curve(p, y, se, 0.62);
  ASSERT_TRUE(c.fitted) << c.note;
  EXPECT_TRUE(c.weighted);
  EXPECT_NE(c.note.find("1 pressure(s) with one converged seed"), std::string::npos) << c.note;
  EXPECT_NEAR(c.fit.law.offset, 0.63, 5.0 * c.fit.sigma_offset + 1e-4);
  // Only one standard error: unweighted.
  const theory::CurveFit u = theory::fit_curve(p, y, {std::nan(""), std::nan(""), std::nan(""), std::nan(""), 1e-4}, 0.62);
  EXPECT_FALSE(u.weighted);
  EXPECT_NE(u.note.find("unweighted"), std::string::npos);
}

TEST(FitCurve, TooFewPointsOrBadDataSayWhy) {
  const theory::CurveFit two = theory::fit_curve({1e4, 1e5}, {6.1, 6.2}, {}, 0.3);
  EXPECT_FALSE(two.fitted);
  EXPECT_NE(two.note.find("at least 3"), std::string::npos);
  // Flat data: no power law to find; reported, not thrown.
  const theory::CurveFit flat = theory::fit_curve({1e4, 1e5, 1e6, 1e7}, {6.0, 6.0, 6.0, 6.0}, {}, 0.3);
  EXPECT_FALSE(flat.fitted);
  EXPECT_FALSE(flat.note.empty());
}

TEST(FitSweep, FitsEachGroupWithEnoughPressures) {
  const theory::OffsetPowerLaw law{6.0, 10e6, 0.30};
  std::vector<SweepRun> runs;
  for (double p : log_spaced(1e4, 1e7, 4))
    for (std::uint64_t s = 1; s <= 2; ++s) {
      SweepRun r = run(3, false, p, s, law(p) + (s == 1 ? 0.01 : -0.01));
      r.phi = 0.63 + std::pow(r.p / 14e9, 0.62) + (s == 1 ? 1e-4 : -1e-4);
      runs.push_back(r);
    }
  runs.push_back(run(3, true, 1e4, 1, 4.5));  // one pressure only: no fit
  const auto fits = fit_sweep(aggregate_runs(runs));
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_FALSE(fits[0].frictional);
  EXPECT_TRUE(fits[0].Z_nonrattler.fitted) << fits[0].Z_nonrattler.note;
  EXPECT_TRUE(fits[0].phi.fitted) << fits[0].phi.note;
  EXPECT_EQ(fits[0].Z_nonrattler.points, 4u);
  EXPECT_NEAR(fits[0].Z_nonrattler.fit.law.offset, 6.0, 0.05);
  EXPECT_TRUE(fits[1].frictional);
  EXPECT_FALSE(fits[1].Z_nonrattler.fitted);
  EXPECT_EQ(fits[1].Z_nonrattler.points, 1u);
}

}  // namespace
}  // namespace granpack
