// The one-contact law against closed forms (docs/physics.md): Hertz (Eq. (3)),
// Mindlin loading (Eq. (38)), the Coulomb cap, the history rotation and
// the torques.
#include <gtest/gtest.h>

#include <cmath>

#include "contact/contact_energy.h"
#include "contact/pair_kernel.h"

using namespace granpack;

namespace {

const Material kGlass;
constexpr double R1 = 0.105e-3, R2 = 0.095e-3;

}  // namespace

TEST(Hertz, ForceEqualsTheHertzLawEq3) {
  const ContactLaw law = ContactLaw::frictionless(kGlass);
  const double R = 2 * R1 * R2 / (R1 + R2);
  for (double rel : {1e-7, 1e-5, 1e-3, 1e-2}) {
    const double r = R1 + R2 - 2 * rel * R;
    const double xi = 0.5 * ((R1 + R2) - r);  // the overlap the kernel sees, exactly
    Vec3 ft = Vec3::Zero();
    const PairForce f = contact_force(law, R1, R2, Vec3::UnitX(), r, PairMotion{}, ft);
    // Eq. (3) written independently with pow: F = 2/3 k_n R^1/2 xi^3/2, k_n = 4 mu/(1-nu).
    const double expected = 2.0 / 3.0 * (4 * 29e9 / 0.8) * std::sqrt(R) * std::pow(xi, 1.5);
    EXPECT_NEAR(f.normal, expected, 1e-12 * expected);
    EXPECT_NEAR(f.on_i.x(), -expected, 1e-12 * expected);  // repulsive: i pushed away from j
    // Stiffness is the derivative dF/dxi: a centred difference of the law
    // itself (relative truncation error ~ (h/xi)^2 = 1e-8, rounding ~ 1e-12).
    const double h = 1e-4 * xi;
    auto force_at = [&](double x) { return normal_elastic(law, x, std::sqrt(R * x)).force; };
    EXPECT_NEAR(f.normal_stiffness, (force_at(xi + h) - force_at(xi - h)) / (2 * h), 1e-7 * f.normal_stiffness);
  }
}

TEST(Hertz, PowerLawOption) {
  ContactLaw law = ContactLaw::frictionless(kGlass);
  law.normal.kind = NormalLaw::Kind::PowerLaw;
  law.normal.exponent = 1.0;  // Princen droplets: linear springs
  law.normal.coefficient = 1e3;
  Vec3 ft = Vec3::Zero();
  const double xi = 1e-7;
  const PairForce f = contact_force(law, R1, R1, Vec3::UnitZ(), 2 * R1 - 2 * xi, PairMotion{}, ft);
  EXPECT_NEAR(f.normal, 1e3 * xi, 1e-12 * 1e3 * xi);
  EXPECT_NEAR(f.normal_stiffness, 1e3, 1e-9);
}

TEST(Hertz, EnergyIsTheIntegralOfTheForce) {
  // U_n(xi) = int_0^xi F_n d(2 xi'): Simpson's rule on a fine grid (error ~ 1e-12).
  const ContactLaw law = ContactLaw::frictionless(kGlass);
  const double xi_max = 1e-6;
  const int steps = 2000;
  double sum = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const double xi = xi_max * k / steps;
    Vec3 ft = Vec3::Zero();
    const double f = xi > 0 ? contact_force(law, R1, R2, Vec3::UnitX(), R1 + R2 - 2 * xi, PairMotion{}, ft).normal : 0.0;
    const double w = (k == 0 || k == steps) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += w * f;
  }
  const double integral = 2.0 * sum * (xi_max / steps) / 3.0;
  EXPECT_NEAR(normal_energy(law, R1, R2, xi_max), integral, 1e-6 * integral);
}

TEST(Mindlin, LoadingFollowsNoSlipSolutionThenCoulombCap) {
  ContactLaw law = ContactLaw::from_material(kGlass);
  law.alpha = 0.7;
  law.friction = 0.3;
  const double r = R1 + R2 - 2 * 2e-7;  // fixed normal overlap
  const double xi = 0.5 * ((R1 + R2) - r);
  const double R = 2 * R1 * R2 / (R1 + R2);
  const double k_s = law.alpha * law.k_t * std::sqrt(R * xi);  // dF_t/ds, Eq. (38)
  const double fn = 2.0 / 3.0 * law.k_n * std::sqrt(R) * std::pow(xi, 1.5);
  const Vec3 n = Vec3::UnitX();
  Vec3 ft = Vec3::Zero();
  // Imposed relative displacement of j along +y in equal increments; s is half of it.
  const double step = 1e-9;
  bool capped = false;
  for (int k = 1; k <= 400; ++k) {
    PairMotion m;
    m.translation = Vec3(0, step, 0);
    const PairForce f = contact_force(law, R1, R2, n, r, m, ft);
    const double s = 0.5 * step * k;
    const double elastic = k_s * s;
    if (elastic < law.friction * fn) {
      // below the cap: F_t = alpha k_t (R xi)^1/2 s, dragging i along +y (sum of k equal terms: round-off only)
      EXPECT_NEAR(ft.y(), elastic, 1e-12 * elastic);
      EXPECT_FALSE(f.sliding);
    } else {
      EXPECT_NEAR(ft.norm(), law.friction * f.normal_elastic, 1e-15 * law.friction * f.normal_elastic);  // exactly mu_f F_n (a few ulps)
      EXPECT_TRUE(f.sliding);
      capped = true;
    }
    EXPECT_NEAR(ft.x(), 0.0, 1e-30);
  }
  EXPECT_TRUE(capped) << "the test must reach the Coulomb limit";
}

TEST(Mindlin, HistoryFollowsARotatingPair) {
  ContactLaw law = ContactLaw::from_material(kGlass);
  law.friction = 1e9;
  const double xi = 2e-7;
  const double r = R1 + R2 - 2 * xi;
  // Two stored forces: one in the plane of rotation, one along the axis.
  for (const Vec3& start : {Vec3(0, 3e-4, 0), Vec3(0, 0, 3e-4), Vec3(0, 2e-4, 1e-4)}) {
    Vec3 ft = start;
    const int steps = 9000;  // 90 degrees about z in 0.01-degree steps
    Vec3 n = Vec3::UnitX();
    for (int k = 1; k <= steps; ++k) {
      const double a = 0.5 * kPi * k / steps;
      n = Vec3(std::cos(a), std::sin(a), 0.0);
      contact_force(law, R1, R2, n, r, PairMotion{}, ft);  // no relative slip: only the frame turns
      EXPECT_NEAR(ft.dot(n), 0.0, 1e-12 * start.norm());
    }
    // Magnitude kept exactly (to round-off accumulated over 9000 rescalings).
    EXPECT_NEAR(ft.norm(), start.norm(), 1e-12 * start.norm());
    // Rigid rotation by 90 degrees about z: (0, y, z) -> (-y, 0, z), to first order in the step (1.7e-4 rad).
    const Vec3 rotated(-start.y(), 0.0, start.z());
    EXPECT_LT((ft - rotated).norm(), 1e-3 * start.norm());
  }
}

TEST(Mindlin, TorquesBalanceTheTangentialForce) {
  ContactLaw law = ContactLaw::from_material(kGlass);
  law.friction = 1e9;
  const double xi = 3e-7;
  const Vec3 n = Vec3(1, 2, 2).normalized();
  const double r = R1 + R2 - 2 * xi;
  Vec3 ft = Vec3::Zero();
  PairMotion m;
  m.translation = Vec3(1e-9, -2e-9, 5e-10);  // relative motion with normal and tangential parts
  m.rotation = Vec3(3e-10, 1e-10, -2e-10);
  const PairForce f = contact_force(law, R1, R2, n, r, m, ft);
  ASSERT_GT(ft.norm(), 0.0);
  EXPECT_NEAR(ft.dot(n), 0.0, 1e-15 * ft.norm());
  // Torque on each grain is R_own n x F_t and is perpendicular to both n and F_t.
  const Vec3 tau_i = R1 * f.n_cross_ft, tau_j = R2 * f.n_cross_ft;
  EXPECT_NEAR(tau_i.norm(), R1 * ft.norm(), 1e-15 * R1 * ft.norm());
  // Orthogonality to round-off, relative to the size of the product.
  EXPECT_NEAR(tau_i.dot(ft), 0.0, 1e-15 * tau_i.norm() * ft.norm());
  EXPECT_NEAR(tau_j.dot(n), 0.0, 1e-15 * tau_j.norm());
  // Angular momentum balance about the origin with x_i = 0, x_j = r n:
  // the torques equal minus the moment of the pair forces up to the arm
  // defect (R_i + R_j - r) n x F_t = 2 xi n x F_t (radius used as arm, as the paper and LAMMPS do).
  const Vec3 moment = (r * n).cross(-f.on_i);
  const Vec3 defect = 2 * xi * n.cross(ft);
  EXPECT_LT((tau_i + tau_j + moment - defect).norm(), 1e-12 * (tau_i.norm() + tau_j.norm()));
}

TEST(Mindlin, SwappingTheGrainsFlipsTheHistory) {
  ContactLaw law = ContactLaw::from_material(kGlass);
  law.friction = 1e9;
  const double xi = 3e-7;
  const Vec3 n = Vec3(0.3, -0.4, 0.5).normalized();
  const double r = R1 + R2 - 2 * xi;
  PairMotion m;
  m.translation = Vec3(2e-9, 1e-9, -1e-9);
  m.rotation = Vec3(1e-10, 0, 3e-10);
  Vec3 ft_ij = Vec3::Zero(), ft_ji = Vec3::Zero();
  const PairForce a = contact_force(law, R1, R2, n, r, m, ft_ij);
  PairMotion mirrored = m;
  mirrored.translation = -m.translation;  // rotation term (R_i w_i + R_j w_j) is symmetric
  const PairForce b = contact_force(law, R2, R1, -n, r, mirrored, ft_ji);
  EXPECT_LT((ft_ij + ft_ji).norm(), 1e-15 * ft_ij.norm());
  EXPECT_LT((a.on_i + b.on_i).norm(), 1e-15 * a.on_i.norm());  // Newton's third law
  EXPECT_LT((a.n_cross_ft - b.n_cross_ft).norm(), 1e-15 * a.n_cross_ft.norm());  // same torque arm sign
}

TEST(Damping, LinearNormalDampingOpposesApproach) {
  ContactLaw law = ContactLaw::frictionless(kGlass);
  law.damping.beta_n = 1e-3;
  const double xi = 1e-7;
  Vec3 ft = Vec3::Zero();
  PairMotion m;
  m.dt = 1e-9;
  m.translation = Vec3(-1e-12, 0, 0);  // j approaches i along -n: xi grows at 0.5e-12/1e-9 m/s
  const PairForce f = contact_force(law, R1, R1, Vec3::UnitX(), 2 * R1 - 2 * xi, m, ft);
  EXPECT_NEAR(f.normal - f.normal_elastic, 1e-3 * 0.5e-3, 1e-18);
}
