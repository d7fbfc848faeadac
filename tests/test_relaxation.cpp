// The relaxation's stopping and step rules (protocol/relaxation.h): a
// stage between compression increments ends once its pressure has settled,
// over a window of four damping times; without a window only balance,
// unjamming or the budget end it; FIRE's step stays within its cap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "dynamics/enthalpy_fire.h"
#include "dynamics/time_step.h"
#include "protocol/relaxation.h"
#include "test_support.h"

using namespace granpack;

namespace {

// A random gas squeezed to phi = 0.68 (overlaps allowed): it carries load at once.
System squeezed_gas(std::uint64_t seed = 5) {
  System s = granpack::testing::gas_system(150, 3, 0.68, seed, ContactLaw::frictionless(Material{}));
  prime_forces(s);
  return s;
}

RelaxSettings damped_settings(const System& s) {
  RelaxSettings rs;
  rs.method = Relaxer::Damped;
  rs.time_step = paper_time_step(0.1, s.particles().min_radius(), Material{});
  rs.damping = {2e-3 / rs.time_step, 2e-3 / rs.time_step};  // the preparation's default: 2e-3 per step
  rs.force_tolerance = 1e-30;                                // out of reach: only the other rules end it
  return rs;
}

}  // namespace

TEST(Relaxation, SettleWindowIsFourDampingTimesInWholeChecks) {
  // 4 / (gamma dt) = 4 / 2e-3 = 2000 steps; 2050 rounds up to 2100.
  RelaxSettings rs;
  rs.time_step = 1e-9;
  rs.damping = {2e-3 / rs.time_step, 0.0};
  settle_over_four_damping_times(rs, 1e-2);
  EXPECT_EQ(rs.settle_window, 2000u);
  rs.damping = {4.0 / (2050.0 * rs.time_step), 0.0};
  settle_over_four_damping_times(rs, 1e-2);
  EXPECT_EQ(rs.settle_window, 2100u);
  rs.damping = {0.0, 0.0};
  EXPECT_THROW(settle_over_four_damping_times(rs, 1e-2), InputError);
}

TEST(Relaxation, AStageEndsOnceItsPressureHasSettled) {
  // Over 12 squeezed gases: each stage ends on the settle rule, on the
  // window grid, after at least two windows. Settled means that one more
  // window moves p by about the tolerance or less, but a squeezed gas may
  // still rearrange after its pressure has settled, and whether one does
  // depends on the trajectory's round-off: measured over seeds 1-12, the
  // move in units of the tolerance had a median of 0.05-0.09 and one seed
  // (of 12) moved 4.6 tolerances, in two builds that differ only in the
  // rounding of the kicks. So the median is held to 0.5 tolerances and at
  // most two seeds of 12 may move more than 2 (a premature end would move
  // most of them by more).
  std::vector<double> moves;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    System s = squeezed_gas(seed);
    RelaxSettings rs = damped_settings(s);
    settle_over_four_damping_times(rs, 1e-2);
    rs.max_steps = 200000;
    const RelaxResult r = relax(s, rs);
    ASSERT_TRUE(r.settled) << "seed " << seed << ", steps " << r.steps;
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.steps % rs.settle_window, 0u);
    EXPECT_GE(r.steps, 2 * rs.settle_window) << "a window needs a reference from the one before";
    EXPECT_LT(r.steps, rs.max_steps);
    const double p = r.pressure;
    RelaxSettings more = damped_settings(s);
    more.max_steps = rs.settle_window;
    const RelaxResult next = relax(s, more);
    moves.push_back(std::abs(next.pressure - p) / (rs.settle_tolerance * p));
  }
  std::vector<double> sorted = moves;
  std::sort(sorted.begin(), sorted.end());
  const double median = 0.5 * (sorted[5] + sorted[6]);
  EXPECT_LT(median, 0.5);
  EXPECT_LE(std::count_if(moves.begin(), moves.end(), [](double m) { return m > 2.0; }), 2);
}

TEST(Relaxation, WithoutAWindowOnlyTheBudgetEndsAnUnbalancedStage) {
  System s = squeezed_gas();
  RelaxSettings rs = damped_settings(s);
  rs.max_steps = 3000;
  const RelaxResult r = relax(s, rs);
  EXPECT_FALSE(r.settled);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.steps, 3000u);
}

TEST(Relaxation, ASettleWindowOffTheCheckGridIsRefused) {
  System s = squeezed_gas();
  RelaxSettings rs = damped_settings(s);
  rs.settle_window = 150;  // not a multiple of the check interval (100)
  EXPECT_THROW(relax(s, rs), InputError);
}

TEST(Relaxation, FireKeepsItsStepWithinTheStabilityCap) {
  // FIRE's step grows by f_inc while the power is positive; the cap
  // dt omega <= max_step_times_frequency (omega of the stiffest contact)
  // must hold for every step it takes, and a cap at or beyond the
  // stability edge of semi-implicit Euler (2) is refused.
  System s = squeezed_gas();
  EnthalpyFireSettings fs;
  fs.cell = CellFreedom::Fixed;
  fs.time_step = paper_time_step(0.1, s.particles().min_radius(), Material{});
  EnthalpyFireState st = EnthalpyFireState::start(fs);
  ForceSummary f = prime_forces(s);
  double largest = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double dt = st.dt;
    largest = std::max(largest, dt * std::sqrt(f.max_contact_frequency2));
    f = enthalpy_fire_step(s, fs, st, f);
  }
  // The cap is applied from the forces of the step before; the stiffest
  // contact changes little in one step (1 % allowed).
  EXPECT_LE(largest, 1.01 * fs.max_step_times_frequency);
  EXPECT_GT(largest, 0.5 * fs.max_step_times_frequency) << "the step should grow to the cap";
  fs.max_step_times_frequency = 2.0;
  EXPECT_THROW(fs.validate(), InputError);
}
