// Two-sphere impacts without global damping (the contact law of
// docs/physics.md "The contact law", integrated by the engine):
//   - oblique impacts from 5 to 89 degrees at alpha = 0, 0.5, 1 and
//     mu_f = 0.3, 1e6: the energy change of the incremental Mindlin law,
//     which is not conservative (Elata & Berryman 1996; docs/physics.md
//     "Energy of the incremental tangential law");
//   - head-on impacts with the two normal damping forms against their
//     closed forms for the restitution coefficient e(v), and the
//     tangential damping beta_t.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/types.h"
#include "dynamics/integrator.h"
#include "dynamics/time_step.h"

using namespace granpack;

namespace {

const Material kGlass;
constexpr double kR0 = 0.105e-3, kR1 = 0.095e-3;

struct Impact {
  double energy_before = 0.0, energy_after = 0.0;  // kinetic, translations and spins [J]
  double normal_restitution = 0.0;                 // -(v_rel . n) after / before
  double tangential_velocity_after = 0.0;          // |v_rel - (v_rel . n) n| of the centres after
  bool separated = false;
};

// Grains 0 and 1 one nanometre apart along x, no spin, relative velocity
// `speed` at `angle` [rad] from the line of centres, centre-of-mass frame.
Impact collide(const ContactLaw& law, double speed, double angle, double step_factor = 0.1) {
  Particles p;
  p.resize(2);
  p.id = {1, 2};
  p.radius = {kR0, kR1};
  p.assign_mass(kGlass);
  p.position[0] = Vec3(1e-3, 1e-3, 1e-3);
  p.position[1] = p.position[0] + Vec3(kR0 + kR1 + 1e-9, 0, 0);
  const Vec3 v_rel = speed * Vec3(-std::cos(angle), std::sin(angle), 0.0);  // of 1 relative to 0
  const double M = p.mass[0] + p.mass[1];
  p.velocity[0] = -p.mass[1] / M * v_rel;
  p.velocity[1] = p.mass[0] / M * v_rel;
  System s(Cell::cube(3, 4e-3), std::move(p), law, 1e-5);
  const double dt = paper_time_step(step_factor, kR1, kGlass);
  prime_forces(s);
  Impact out;
  out.energy_before = s.kinetic_energy();
  const Vec3 n0 = Vec3::UnitX();
  const double vn0 = v_rel.dot(n0);
  bool touched = false;
  for (int k = 0; k < 4000000; ++k) {
    const ForceSummary f = velocity_verlet_step(s, dt, Mat3::Zero(), GlobalDamping{});
    if (f.contacts > 0) {
      touched = true;
    } else if (touched) {
      out.separated = true;
      break;
    }
  }
  const auto& q = s.particles();
  const Vec3 n = (q.position[1] - q.position[0]).normalized();
  const Vec3 w = q.velocity[1] - q.velocity[0];
  out.energy_after = s.kinetic_energy();
  out.normal_restitution = -w.dot(n) / vn0;
  out.tangential_velocity_after = (w - w.dot(n) * n).norm();
  return out;
}

constexpr double kDegree = 3.14159265358979323846 / 180.0;

}  // namespace

ContactLaw law_with(double alpha, double friction) {
  ContactLaw law = ContactLaw::from_material(kGlass);
  law.alpha = alpha;
  law.friction = friction;
  if (alpha == 0.0) law.tangential = TangentialLaw::None;
  return law;
}

// Energy change (after / before - 1) of oblique impacts at 0.1 m/s, printed
// as a table and bounded per law. Measured at the default step (a = 0.1):
//   alpha = 0 (Hertz alone, conservative): |change| <= 4e-7 at every angle,
//     the integrator's error (velocity Verlet; the head-on test of
//     test_dynamics bounds it by 1e-6);
//   mu_f = 0.3, alpha = 0.5 and 1: a loss at every angle, 2.4e-4 .. 24 %
//     (sliding, and the spring energy dropped when the contact opens);
//   mu_f = 1e6, alpha = 0.5: a loss, up to 23 % at 85 degrees;
//   mu_f = 1e6, alpha = 1: a gain, 1.5e-4 at 5 degrees to 1.8 % at 80.
// Bounds: no gain above the integrator's 1e-6 except at mu_f = 1e6,
// alpha = 1, whose gain must stay below 2.5 % (docs/physics.md "Energy of
// the incremental tangential law"; the largest measured, 1.8 %, plus the
// 10 % the default step adds to it, see StepConvergence, and a margin).
TEST(ObliqueImpact, EnergyOfTheIncrementalMindlinLaw) {
  for (double friction : {0.3, 1e6})
    for (double alpha : {0.0, 0.5, 1.0}) {
      const ContactLaw law = law_with(alpha, friction);
      const bool gains = friction > 1.0 && alpha == 1.0;
      std::printf("mu_f %g alpha %.1f:", friction, alpha);
      for (double degrees : {5.0, 15.0, 30.0, 45.0, 60.0, 70.0, 80.0, 85.0, 89.0}) {
        const Impact r = collide(law, 0.1, degrees * kDegree);
        ASSERT_TRUE(r.separated) << degrees;
        const double change = r.energy_after / r.energy_before - 1.0;
        std::printf(" %g: %+.2e", degrees, change);
        if (alpha == 0.0) {
          EXPECT_LT(std::abs(change), 1e-6) << degrees;
        }
        if (gains) {
          EXPECT_GT(change, 0.0) << degrees;
          EXPECT_LT(change, 0.025) << degrees;
        } else {
          EXPECT_LT(change, 1e-6) << "mu_f " << friction << " alpha " << alpha << " at " << degrees;
        }
      }
      std::printf("\n");
    }
}

// The gain is the law's, not the integrator's: it converges with the step.
// Measured at 80 degrees: +1.7986e-2 (a = 0.1), +1.6480e-2 (0.05),
// +1.6482e-2 (0.025); the last two agree to 1.2e-4 relative. Bound 1e-3.
TEST(ObliqueImpact, TheGainConvergesWithTheStep) {
  const ContactLaw law = law_with(1.0, 1e6);
  const double half = collide(law, 0.1, 80 * kDegree, 0.05).energy_after;
  const Impact quarter = collide(law, 0.1, 80 * kDegree, 0.025);
  const double g_half = half / quarter.energy_before - 1.0, g_quarter = quarter.energy_after / quarter.energy_before - 1.0;
  std::printf("80 degrees, alpha 1, mu_f 1e6: gain %.5e (a = 0.05), %.5e (a = 0.025)\n", g_half, g_quarter);
  EXPECT_GT(g_quarter, 0.01);
  EXPECT_NEAR(g_half / g_quarter, 1.0, 1e-3);
}

// Head-on impacts with normal damping, against the first-order closed form
// of the energy the damping force takes along the undamped Hertz path
// (docs/physics.md "Damping"). With the total compression delta = 2 xi,
// reduced mass m and rho = (2/3) k_n R^(1/2) 2^(-3/2) (Hertz: F = rho
// delta^(3/2)), the path has delta_dot = v (1 - (delta/delta_m)^(5/2))^(1/2),
// delta_m = (5 m v^2 / (4 rho))^(2/5), and 1 - e = Delta E / (m v^2):
//   linear, F = beta_n dxi/dt:
//     1 - e = beta_n delta_m I / (m v),  I = (2/5) B(2/5, 3/2)         ~ v^(-1/5)
//   Brilliantov (Eq. (B1)), F = (2/3) A k_n R^(1/2) xi^(1/2) dxi/dt = rho A delta^(1/2) delta_dot:
//     1 - e = 2 rho A delta_m^(3/2) J / (m v),  J = (2/5) B(3/5, 3/2) ~ v^(+1/5)
// The paper's A is 3/2 of Brilliantov's (his force has (3/2) A rho). The
// damping strengths give 1 - e ~ 1e-3, so the second-order terms are
// ~1e-3 of it; the clipped tail (the sum never attracts) is smaller still.
// Measured at 0.01, 0.1, 1 m/s: linear 1 - e = (0.9961, 0.9973, 0.9963)e-3,
// Brilliantov (0.9993, 0.9998, 1.0008)e-3, both across the v^(-1/5) and
// v^(1/5) laws. Bounds: 1 % of 1 - e (linear), 0.75 % (Brilliantov).
struct HeadOn {
  double m, rho, v;
  double delta_m() const { return std::pow(5.0 * m * v * v / (4.0 * rho), 0.4); }
};

HeadOn head_on(double v) {
  const double m0 = kGlass.density * 4.0 / 3.0 * kPi * kR0 * kR0 * kR0, m1 = kGlass.density * 4.0 / 3.0 * kPi * kR1 * kR1 * kR1;
  const double R = 2.0 * kR0 * kR1 / (kR0 + kR1);
  return {m0 * m1 / (m0 + m1), 2.0 / 3.0 * kGlass.k_n() * std::sqrt(R) * std::pow(2.0, -1.5), v};
}

TEST(NormalDamping, RestitutionFollowsTheFirstOrderClosedForm) {
  const double I = 0.4 * std::beta(0.4, 1.5), J = 0.4 * std::beta(0.6, 1.5);
  for (double v : {0.01, 0.1, 1.0}) {
    const HeadOn h = head_on(v);
    ContactLaw linear = law_with(0.0, 0.3), visco = law_with(0.0, 0.3);
    // Strengths for 1 - e = 1e-3 at this speed, from the closed forms.
    linear.damping.beta_n = 1e-3 * h.m * v / (h.delta_m() * I);
    visco.damping.brilliantov_A = 1e-3 * h.m * v / (2.0 * h.rho * std::pow(h.delta_m(), 1.5) * J);
    const double e_linear = collide(linear, v, 0.0).normal_restitution;
    const double e_visco = collide(visco, v, 0.0).normal_restitution;
    std::printf("v %g: beta_n %.3g N s/m: 1 - e = %.5e (closed form 1e-3); A %.3g s: 1 - e = %.5e (closed form 1e-3)\n", v,
                linear.damping.beta_n, 1.0 - e_linear, visco.damping.brilliantov_A, 1.0 - e_visco);
    EXPECT_NEAR((1.0 - e_linear) / 1e-3, 1.0, 0.01) << v;
    EXPECT_NEAR((1.0 - e_visco) / 1e-3, 1.0, 0.0075) << v;
  }
}

// beta_t ds/dt: it only takes energy, in proportion to beta_t while small
// (measured: 45 degrees, 0.1 m/s, beta_t = 1e-4 and 2e-4 N s/m take 0.52 %
// and 1.01 %, ratio 1.967; bound 2 +- 0.1), and leaves a head-on impact
// (no tangential motion) exactly as it was.
TEST(TangentialDamping, TakesEnergyInProportionAndIgnoresHeadOnImpacts) {
  const ContactLaw plain = law_with(1.0, 1e6);
  double loss[2];
  for (int k = 0; k < 2; ++k) {
    ContactLaw damped = plain;
    damped.damping.beta_t = (k + 1) * 1e-4;
    const Impact a = collide(plain, 0.1, 45 * kDegree), b = collide(damped, 0.1, 45 * kDegree);
    loss[k] = (a.energy_after - b.energy_after) / a.energy_before;
    EXPECT_GT(loss[k], 0.0);
    const Impact straight = collide(damped, 0.1, 0.0), undamped = collide(plain, 0.1, 0.0);
    EXPECT_EQ(straight.normal_restitution, undamped.normal_restitution);
  }
  std::printf("45 degrees: beta_t 1e-4 takes %.4e of the energy, 2e-4 takes %.4e (ratio %.4f)\n", loss[0], loss[1],
              loss[1] / loss[0]);
  EXPECT_NEAR(loss[1] / loss[0], 2.0, 0.1);
}
