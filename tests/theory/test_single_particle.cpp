// Single-particle relaxation (single_particle.h, Eqs. (53)-(60)): hand-checkable
// grains, force and torque balance after relaxation, EMT recovered without
// relaxation on an isotropic contact set, relaxation only lowers the moduli
// and the moduli grow with alpha.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "core/error.h"
#include "core/random.h"
#include "theory/emt.h"
#include "theory/single_particle.h"
#include "theory/synthetic_contacts.h"

using namespace granpack;
using namespace granpack::theory;

namespace {

const Material kGlass;
constexpr double R = 1e-4;

Mat3 random_symmetric(Random& rng) {
  Mat3 a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a(i, j) = rng.uniform(-1, 1);
  return 1e-6 * (a + a.transpose());
}

}  // namespace

TEST(RelaxGrain, TwoOppositeContactsAreBalanced) {
  // Contacts at +-x, K_N = 2, K_T = 1 [N/m], under eps_xx = d: u = +-2R d x,
  // the forces cancel, nothing relaxes and W = 2 * (1/2) K_N (2R d)^2 = 8 R^2 d^2.
  const GrainContacts g{{Vec3(2 * R, 0, 0), R, 2.0, 1.0}, {Vec3(-2 * R, 0, 0), R, 2.0, 1.0}};
  Mat3 eps = Mat3::Zero();
  const double d = 1e-6;
  eps(0, 0) = d;
  const GrainRelaxation r = relax_grain(g, eps, 1.0);
  EXPECT_NEAR(r.work_affine, 8 * R * R * d * d, 1e-15 * 8 * R * R * d * d);
  EXPECT_NEAR(r.work, r.work_affine, 1e-15 * r.work_affine);
  EXPECT_LT(r.X.norm(), 1e-25);
}

TEST(RelaxGrain, OneContactRelaxesCompletely) {
  // A grain with a single contact follows its neighbour: X = u, W = 0.
  const GrainContacts g{{Vec3(0, 0, 2 * R), R, 3.0, 2.0}};
  Mat3 eps = Mat3::Zero();
  eps(2, 2) = 1e-6;
  eps(0, 2) = eps(2, 0) = 5e-7;
  const GrainRelaxation r = relax_grain(g, eps, 1.0);
  EXPECT_GT(r.work_affine, 0.0);
  EXPECT_NEAR(r.work, 0.0, 1e-12 * r.work_affine);
  EXPECT_TRUE(r.singular);  // rotation about the contact normal is free
}

TEST(RelaxGrain, RelaxedGrainIsInEquilibrium) {
  // After the 6x6 solve the Eq. (59) forces on the grain sum to zero, and so do
  // their torques about its centre; W_a equals the spring energy at the
  // relaxed position (Eq. (60) is the energy of the minimum).
  Random rng(7);
  GrainContacts g;
  for (int q = 0; q < 7; ++q) {
    const Vec3 n = Vec3(rng.normal(), rng.normal(), rng.normal()).normalized();
    g.push_back(hertz_mindlin_contact(kGlass, n, R, R * rng.uniform(0.8, 1.2), 1e-4 * R));
  }
  const Mat3 eps = random_symmetric(rng);
  for (double alpha : {0.3, 1.0}) {
    const GrainRelaxation r = relax_grain(g, eps, alpha);
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
    double energy = 0.0, scale = 0.0;
    for (const auto& q : g) {
      const Vec3 n = q.branch.normalized(), c = q.lever * n;
      const Vec3 delta = eps * q.branch - r.X - r.omega.cross(c);
      const Vec3 f = q.k_normal * n * n.dot(delta) + alpha * q.k_tangential * (delta - n * n.dot(delta));  // Eq. (59)
      force += f;
      torque += c.cross(f);
      energy += 0.5 * delta.dot(f);
      scale += f.norm();
    }
    // Residuals are rounding of sums of ~7 terms of size `scale`: 1e-12.
    EXPECT_LT(force.norm(), 1e-12 * scale);
    EXPECT_LT(torque.norm(), 1e-12 * scale * R);
    EXPECT_NEAR(r.work, energy, 1e-12 * r.work_affine);
    EXPECT_LE(r.work, r.work_affine);
  }
}

TEST(SingleParticle, NoRelaxationOnIsotropicContactsIsEmt) {
  // 400 grains, each a randomly rotated Fibonacci set of 48 directions.
  // The isotropic projections K, mu of the affine tensor equal EMT for ANY
  // set of directions (n.n = 1 makes the traces of sum nnnn exact), so they
  // check the normalisation (stiffnesses, volume, the 1/2 per contact) to
  // rounding, 1e-12. The single direction mu_xy depends on how well the
  // directions are spread: 1.2e-4 at most over seeds 1, 2, 5, 11, so a
  // 1 % bound has a wide margin.
  const double p = 1e5, phi = 0.64;
  const int z = 48;
  const SyntheticPacking s = synthetic_packing(kGlass, 400, z, R, p, phi, ContactDirections::Spread, 11);
  for (double alpha : {0.0, 0.5, 1.0}) {
    const SingleParticleModuli m = single_particle_moduli(s.grains, s.volume, alpha);
    const EmtModuli e = emt_3d(kGlass, {p, phi, static_cast<double>(z), alpha});
    EXPECT_NEAR(m.bulk_affine, e.bulk, 1e-12 * e.bulk) << alpha;
    EXPECT_NEAR(m.shear_affine, e.shear, 1e-12 * e.shear) << alpha;
    EXPECT_NEAR(m.shear_xy_affine, e.shear, 0.01 * e.shear) << alpha;
    // Relaxation can only lower: every direction of C_affine - C_relaxed is >= 0.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> diff(Eigen::MatrixXd(m.stiffness_affine - m.stiffness));
    EXPECT_GE(diff.eigenvalues().minCoeff(), -1e-12 * m.stiffness_affine.norm());
    EXPECT_LE(m.bulk, m.bulk_affine * (1 + 1e-12));
    EXPECT_LE(m.shear, m.shear_affine * (1 + 1e-12));
  }
}

TEST(SingleParticle, TwoDimensionalNoRelaxationIsTheTwoDimensionalEmt) {
  // In-plane random directions, z = 4: the 2D projections
  // K = (C11 + C22 + 2 C12)/4 and mu = (C11 + C22 - 2 C12 + 4 C66)/8 use
  // only the traces of sum nnnn, so they equal the 2D EMT for any in-plane
  // directions, to rounding (1e-12).
  const double p = 20.0, phi = 0.84;
  const SyntheticPacking s = synthetic_packing(kGlass, 300, 4, R, p, phi, ContactDirections::Random, 3, 2);
  for (const auto& g : s.grains)
    for (const auto& q : g) ASSERT_EQ(q.branch.z(), 0.0);
  EXPECT_NEAR(s.volume, 300 * 3.14159265358979323846 * R * R / phi, 1e-15 * s.volume);
  for (double alpha : {0.0, 1.0}) {
    const SingleParticleModuli m = single_particle_moduli(s.grains, s.volume, alpha, 2);
    const EmtModuli e = emt_2d(kGlass, {p, phi, 4.0, alpha}, R);
    EXPECT_NEAR(m.bulk_affine, e.bulk, 1e-12 * e.bulk) << alpha;
    EXPECT_NEAR(m.shear_affine, e.shear, 1e-12 * e.shear) << alpha;
    EXPECT_LE(m.bulk, m.bulk_affine * (1 + 1e-12));
    EXPECT_LT(m.shear, m.shear_affine);  // random, unbalanced directions relax
  }
  // A branch vector out of the plane is refused in 2D.
  std::vector<GrainContacts> bent{{{Vec3(2 * R, 0, R), R, 1.0, 1.0}}};
  EXPECT_THROW(single_particle_moduli(bent, 1.0, 1.0, 2), InputError);
}

TEST(SingleParticle, RelaxationLowersModuliOfDisorderedContacts) {
  // Random (unbalanced) directions, z = 6: relaxation lowers both moduli,
  // the shear modulus far more at alpha = 0, and the moduli grow with alpha
  // (the energy of each grain is a minimum of a form that grows with alpha).
  const SyntheticPacking s = synthetic_packing(kGlass, 500, 6, R, 1e5, 0.64, ContactDirections::Random, 3);
  const auto sweep = single_particle_moduli(s.grains, s.volume, std::vector<double>{0.0, 0.25, 0.5, 1.0, 2.0});
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    const auto& m = sweep[k];
    EXPECT_LT(m.bulk, m.bulk_affine) << m.alpha;
    EXPECT_LT(m.shear, m.shear_affine) << m.alpha;
    if (k > 0) {
      EXPECT_GT(m.bulk, sweep[k - 1].bulk * (1 - 1e-12)) << m.alpha;
      EXPECT_GT(m.shear, sweep[k - 1].shear) << m.alpha;
    }
  }
  EXPECT_LT(sweep[0].shear / sweep[0].shear_affine, sweep[3].shear / sweep[3].shear_affine);
  EXPECT_EQ(sweep[0].singular_grains, 500u);  // alpha = 0: rotations are free
}

TEST(SingleParticle, EmtOverlapIsWaltonsFormula) {
  // xi = R [(3 pi/2)(1 - nu) p / (phi Z mu_g)]^(2/3) equals R e of the EMT.
  const double xi = emt_overlap(kGlass, 1e5, 0.64, 6.0, R);
  EXPECT_NEAR(xi, R * emt_3d(kGlass, {1e5, 0.64, 6.0, 1.0}).strain, 1e-14 * xi);
}
