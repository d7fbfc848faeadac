// The Mindlin–Deresiewicz microslip law (Appendix A, contact/microslip.h)
// against its closed forms under a constant normal force N:
//   loading    T = mu N [1 - (1 - 2 k s / (3 mu N))^(3/2)]
//   unloading  T = T* - 2 mu N [1 - (1 - k (s* - s) / (3 mu N))^(3/2)]   (Masing)
// and against the no-slip spring where microslip cannot occur.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/microslip.h"
#include "contact/pair_kernel.h"
#include "core/error.h"

namespace granpack {
namespace {

constexpr double kStiffness = 2e6;  // k = dF_t/ds [N/m]
constexpr double kNormal = 10.0;    // N [N]
constexpr double kMu = 0.3;

double loading_curve(double s) { return kMu * kNormal * (1.0 - std::pow(1.0 - 2.0 * kStiffness * s / (3.0 * kMu * kNormal), 1.5)); }
double unloading_curve(double t_star, double back) {
  return t_star - 2.0 * kMu * kNormal * (1.0 - std::pow(1.0 - kStiffness * back / (3.0 * kMu * kNormal), 1.5));
}

// Drives one contact along x in `steps` equal increments of ds.
struct Contact {
  Vec3 ft = Vec3::Zero();
  MicroslipState state;
  Contact() { state.normal_previous = kNormal; }
  void move(double distance, int steps, double normal = kNormal) {
    const double n0 = state.normal_previous;
    for (int k = 1; k <= steps; ++k)
      microslip_increment(kStiffness, Vec3(distance / steps, 0, 0), n0 + (normal - n0) * k / steps, kMu, ft, state);
  }
  double T() const { return ft.x(); }
};

// Full slip under loading at s_slip = 3 mu N / (2 k).
const double kSlipDistance = 1.5 * kMu * kNormal / kStiffness;
// Explicit update of dT = k theta(T) ds: the error is O(ds) while theta is
// smooth; with 20000 steps per slip distance it is 1.4e-5 of mu N at
// s = 0.9 s_slip and halves with the step (checked by hand: 5.5e-5, 2.7e-5,
// 1.4e-5, 6.8e-6 for 4500..36000 steps), so 1e-4 of mu N bounds it.
constexpr int kStepsPerSlip = 20000;

TEST(Microslip, LoadingFollowsMindlinDeresiewicz) {
  Contact c;
  for (double fraction : {0.2, 0.5, 0.9}) {
    Contact fresh;
    const double s = fraction * kSlipDistance;
    fresh.move(s, static_cast<int>(fraction * kStepsPerSlip));
    EXPECT_NEAR(fresh.T(), loading_curve(s), 1e-4 * kMu * kNormal) << "s / s_slip = " << fraction;
  }
  // The initial stiffness is the no-slip one; the tangent softens to zero at full slip.
  c.move(1e-3 * kSlipDistance, 20);
  EXPECT_NEAR(c.T() / (1e-3 * kSlipDistance), kStiffness, 2e-3 * kStiffness);
}

TEST(Microslip, UnloadingAndReloadingFollowMasing) {
  Contact c;
  const double s_star = 0.6 * kSlipDistance;
  c.move(s_star, static_cast<int>(0.6 * kStepsPerSlip));
  const double t_star = c.T();
  const double back = 0.5 * s_star;
  c.move(-back, static_cast<int>(0.3 * kStepsPerSlip));
  EXPECT_EQ(c.state.stage, MicroslipState::Unloading);
  EXPECT_NEAR(c.T(), unloading_curve(t_star, back), 1e-3 * kMu * kNormal);
  // Reloading back to s*: the Masing loop closes at T* (within the O(ds) drift).
  c.move(back, static_cast<int>(0.3 * kStepsPerSlip));
  EXPECT_NEAR(c.T(), t_star, 2e-3 * kMu * kNormal);
  // Unloading past -s* reaches -T* and turns into loading the other way,
  // on the virgin curve mirrored: T(-1.2 s*) = -T_loading(1.2 s*).
  c.move(-2.2 * s_star, static_cast<int>(1.32 * kStepsPerSlip));
  EXPECT_EQ(c.state.stage, MicroslipState::Loading);
  EXPECT_LT(c.state.direction.x(), 0.0);
  EXPECT_NEAR(c.T(), -loading_curve(1.2 * s_star), 3e-3 * kMu * kNormal);
}

TEST(Microslip, NeverExceedsCoulombAndDissipatesOnACycle) {
  Contact c;
  c.move(2.0 * kSlipDistance, 2 * kStepsPerSlip);
  // theta is taken at the start of each step, so the explicit update can
  // overshoot mu N by at most (k ds / (mu N))^(3/2) = (7.5e-5)^(3/2) < 1e-6
  // relative (the kernel's Coulomb cap removes it).
  EXPECT_LE(c.T(), kMu * kNormal * (1.0 + 1e-6));
  EXPECT_GT(c.T(), 0.99 * kMu * kNormal);
  // Work on a closed cycle s: 0 -> s* -> -s* -> s*: positive (hysteresis).
  Contact d;
  double work = 0.0;
  const int n = kStepsPerSlip / 2;
  const double s_star = 0.5 * kSlipDistance, ds = s_star / n;
  auto leg = [&](double sign, int steps) {
    for (int k = 0; k < steps; ++k) {
      const double before = d.T();
      microslip_increment(kStiffness, Vec3(sign * ds, 0, 0), kNormal, kMu, d.ft, d.state);
      work += 0.5 * (before + d.T()) * sign * ds;
    }
  };
  leg(+1, n);
  const double loaded = work;
  leg(-1, 2 * n);
  leg(+1, 2 * n);
  EXPECT_GT(work - loaded, 0.01 * kMu * kNormal * s_star);  // the loop area, of order mu N s*
}

TEST(Microslip, NoMicroslipWhenTheNormalLoadGrowsFaster) {
  // |k ds| < mu dN: eps = 1, the increment is the no-slip spring's.
  Contact c;
  const double ds = 1e-9;
  const double dN = 2.0 * kStiffness * ds / kMu;
  microslip_increment(kStiffness, Vec3(ds, 0, 0), kNormal + dN, kMu, c.ft, c.state);
  EXPECT_DOUBLE_EQ(c.T(), kStiffness * ds);
}

TEST(Microslip, LargeFrictionIsTheNoSlipSpringInTheKernel) {
  // theta = (1 - T / (mu N))^(1/3) -> 1 as mu -> infinity: the pair kernel
  // with the microslip law and mu_f = 1e6 gives Mindlin's force to
  // O(T / (mu N)) = 1e-9 relative.
  ContactLaw mindlin;
  mindlin.k_n = 1e11;
  mindlin.k_t = 8e10;
  mindlin.friction = 1e6;
  ContactLaw micro = mindlin;
  micro.tangential = TangentialLaw::Microslip;
  Vec3 ft_a = Vec3::Zero(), ft_b = Vec3::Zero();
  MicroslipState slip;
  const Vec3 n(0, 0, 1);
  for (int k = 0; k < 100; ++k) {
    PairMotion m;
    m.dt = 1e-7;
    m.translation = Vec3(1e-9 * std::cos(0.1 * k), 1e-9 * std::sin(0.07 * k), 0);
    const double r = 2e-3 - 2e-6 - 1e-8 * k;
    const PairForce a = contact_force(mindlin, 1e-3, 1e-3, n, r, m, ft_a);
    const PairForce b = contact_force(micro, 1e-3, 1e-3, n, r, m, ft_b, &slip);
    ASSERT_NEAR((a.on_i - b.on_i).norm(), 0.0, 1e-9 * a.on_i.norm());
  }
  EXPECT_GT(ft_a.norm(), 0.0);
}

TEST(Microslip, NamesRoundTrip) {
  for (TangentialLaw law : {TangentialLaw::None, TangentialLaw::Mindlin, TangentialLaw::Microslip})
    EXPECT_EQ(tangential_law_from_string(to_string(law), "key"), law);
  EXPECT_THROW(tangential_law_from_string("sticky", "contact.tangential"), InputError);
}

}  // namespace
}  // namespace granpack
