// The linearised contact network against the contact law it linearises
// (docs/linear_response.md §2–§4): the stiffness blocks and the affine force
// field must equal finite differences of the forces and torques that the
// pair kernel (one contact) and the engine (a whole configuration) give for
// small displacements, rotations and strains with fresh springs. Also the
// Voigt helpers: the Wallace correction and the moduli of an isotropic tensor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "contact/pair_kernel.h"
#include "core/random.h"
#include "core/random_gas.h"
#include "measure/contacts.h"
#include "response/stiffness.h"
#include "response/voigt.h"
#include "kernel_differences.h"

using namespace granpack;
using granpack::testing::engine_forces;
using granpack::testing::kernel_forces;

namespace {

ContactLaw law_with_alpha(double alpha) {
  ContactLaw law = ContactLaw::from_material(Material{});
  law.alpha = alpha;
  if (alpha == 0.0) law.tangential = TangentialLaw::None;
  law.friction = 1e6;  // the paper's moduli protocol: a large mu_f, no sliding
  return law;
}

Vec3 random_unit(Random& rng) {
  for (;;) {
    const Vec3 v(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    if (v.squaredNorm() > 0.01 && v.squaredNorm() <= 1.0) return v.normalized();
  }
}

// A random overlapping gas: arbitrary contact geometry, overlaps from 0 to ~R.
System overlapping_gas(int dim, std::uint64_t seed, double alpha) {
  GasSpec spec;
  spec.n = dim == 3 ? 120 : 100;
  spec.dim = dim;
  spec.packing_fraction = dim == 3 ? 0.6 : 0.8;
  Random rng(seed);
  Gas g = random_gas(spec, Material{}, rng);
  System s(g.cell, std::move(g.particles), law_with_alpha(alpha), 1e-5);
  s.compute_forces(StepIncrement{});
  return s;
}

double min_overlap(const System& s) {
  double m = INFINITY;
  for (const ContactRecord& k : contact_records(s)) m = std::min(m, k.overlap);
  return m;
}

}  // namespace

TEST(ContactStiffness, MatchesFiniteDifferencesOfThePairKernel) {
  // One contact of bidisperse grains at xi = 1e-3 R in a random direction,
  // random displacements and rotations of amplitude h = 1e-4 xi. Central
  // differences are exact for the linear part; the error is the cubic
  // term, (h / xi)^2 ~ 1e-8 relative: tolerance 1e-6 of |H q|.
  Random rng(11);
  const double Ri = 0.105e-3, Rj = 0.095e-3;
  for (double alpha : {0.0, 0.3, 1.0}) {
    const ContactLaw law = law_with_alpha(alpha);
    for (int trial = 0; trial < 20; ++trial) {
      const double xi = 1e-3 * Ri * rng.uniform(0.1, 1.0);
      const Vec3 n = random_unit(rng);
      const Vec3 d0 = (Ri + Rj - 2.0 * xi) * n;
      Vec3 ft = Vec3::Zero();
      const PairForce f0 = contact_force(law, Ri, Rj, n, d0.norm(), PairMotion{}, ft);
      ContactStiffness c;
      c.branch = d0;
      c.normal = n;
      c.normal_force = f0.normal_elastic;
      c.k_normal = 0.5 * f0.normal_stiffness;
      c.k_tangential = f0.tangential_stiffness;
      // xi is recomputed from r = |d0| by the kernel: equal to ~1e-13 relative.
      EXPECT_NEAR(c.k_tangential, 0.5 * alpha * law.k_t * std::sqrt(reduced_radius(Ri, Rj) * xi), 1e-9 * c.k_normal);
      ContactVector q;
      for (int a = 0; a < 12; ++a) q(a) = 1e-4 * xi * rng.uniform(-1, 1);
      const ContactVector fd = 0.5 * (kernel_forces(law, Ri, Rj, d0, q) - kernel_forces(law, Ri, Rj, d0, -q));
      const ContactVector linear = -(contact_hessian(c) * q);
      EXPECT_LT((fd - linear).norm(), 1e-6 * linear.norm()) << "alpha " << alpha << "\nfd " << fd.transpose()
                                                             << "\nlinear " << linear.transpose();
      // The affine force field: a strain e moves d by e d and nothing else.
      Mat3 e;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b <= a; ++b) e(a, b) = e(b, a) = rng.uniform(-1, 1);
      e *= 1e-4 * xi / d0.norm();
      ContactVector qa = ContactVector::Zero();
      qa.segment<3>(6) = e * d0;  // the affine change of the branch, carried by j
      const ContactVector fa = 0.5 * (kernel_forces(law, Ri, Rj, d0, qa) - kernel_forces(law, Ri, Rj, d0, -qa));
      const ContactVector aff = affine_force(c, e);
      EXPECT_LT((fa - aff).norm(), 1e-6 * aff.norm());
    }
    // Symmetric (a Hessian), with the translation of the pair as a null vector.
    ContactStiffness c;
    c.branch = 0.2e-3 * random_unit(rng);
    c.normal = c.branch.normalized();
    c.normal_force = 1e-2;
    c.k_normal = 1e5;
    c.k_tangential = alpha * 8e4;
    const ContactBlock H = contact_hessian(c);
    EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
    ContactVector t = ContactVector::Zero();
    t.segment<3>(0) = t.segment<3>(6) = Vec3(1, 2, 3);
    EXPECT_LT((H * t).norm(), 1e-12 * H.norm() * t.norm());
  }
}

TEST(ContactStiffness, PackingMatrixMatchesTheEngine) {
  // The assembled H and f against the engine's forces and torques (all
  // grains free, fresh springs) for a random overlapping gas, 3D and 2D.
  // Amplitude 1e-3 of the smallest overlap, so no contact opens or closes;
  // truncation (1e-3)^2 of the smallest contact's force change at most,
  // round-off ~1e-16 F_max / (k h), both well below 1e-5 of |H q|.
  for (int dim : {3, 2})
    for (double alpha : {0.0, 0.5}) {
      const System s = overlapping_gas(dim, 21, alpha);
      const std::vector<ContactStiffness> contacts = linearise_contacts(s, contact_records(s), alpha);
      ASSERT_GT(contacts.size(), s.size());
      const DofMap dofs = DofMap::build(dim, alpha > 0.0, s.size(), {}, false);
      EXPECT_EQ(dofs.count, static_cast<int>(s.size()) * (dim + (alpha > 0.0 ? (dim == 3 ? 3 : 1) : 0)));
      const Eigen::SparseMatrix<double> H = stiffness_matrix(contacts, dofs);
      const double h = 1e-3 * min_overlap(s);
      Random rng(3);
      Eigen::VectorXd q(dofs.count);
      for (int k = 0; k < dofs.count; ++k) q(k) = h * rng.uniform(-1, 1);
      const Eigen::VectorXd fd =
          0.5 * (engine_forces(s, dofs, q, Mat3::Zero()) - engine_forces(s, dofs, -q, Mat3::Zero()));
      const Eigen::VectorXd linear = -(H * q);
      EXPECT_LT((fd - linear).norm(), 1e-5 * linear.norm()) << "dim " << dim << " alpha " << alpha;
      // Affine force field of each unit strain.
      const double strain = 1e-3 * min_overlap(s) / (2.0 * s.particles().max_radius());
      for (int I = 0; I < voigt_size(dim); ++I) {
        const Mat3 e = strain * unit_voigt_strain(dim, I);
        const Eigen::VectorXd fa = 0.5 * (engine_forces(s, dofs, Eigen::VectorXd::Zero(dofs.count), e) -
                                          engine_forces(s, dofs, Eigen::VectorXd::Zero(dofs.count), -e));
        const Eigen::VectorXd aff = affine_forces(contacts, dofs, {e});
        EXPECT_LT((fa - aff).norm(), 1e-5 * aff.norm()) << "dim " << dim << " alpha " << alpha << " strain " << I;
      }
    }
}

TEST(Voigt, WallaceCorrectionForIsotropicPrestress) {
  // sigma = p I (compressive positive): B - C = -(p/2)(d_ik d_jl + d_il d_jk) + p d_ij d_kl.
  const double p = 2.5e5;
  for (int dim : {3, 2}) {
    const VoigtMatrix D = prestress_correction(p * Mat3::Identity(), dim);
    const int n = voigt_size(dim);
    for (int I = 0; I < n; ++I)
      for (int J = 0; J < n; ++J) {
        double expected = 0.0;
        if (I < dim && J < dim) expected = I == J ? 0.0 : p;  // -p + p on the diagonal
        if (I >= dim && I == J) expected = -p / 2;
        EXPECT_DOUBLE_EQ(D(I, J), expected) << I << "," << J;
      }
    const Moduli m = moduli_of(D, dim);
    EXPECT_NEAR(m.bulk, p * (1.0 - 1.0 / dim), 1e-9 * p);  // 3D: 2p/3, 2D: p/2
    EXPECT_NEAR(m.shear, -p / 2, 1e-9 * p);
  }
}

TEST(Voigt, ModuliOfAnIsotropicTensorAndNegativeFlag) {
  const double K = 3e8, mu = 1e8;
  for (int dim : {3, 2}) {
    const int n = voigt_size(dim);
    VoigtMatrix C = VoigtMatrix::Zero(n, n);
    for (int I = 0; I < dim; ++I)
      for (int J = 0; J < dim; ++J) C(I, J) = K - 2.0 * mu / dim + (I == J ? 2.0 * mu : 0.0);
    for (int I = dim; I < n; ++I) C(I, I) = mu;
    Moduli m = moduli_of(C, dim);
    EXPECT_NEAR(m.bulk, K, 1e-9 * K);
    EXPECT_NEAR(m.shear, mu, 1e-9 * K);
    EXPECT_NEAR(m.min_shear, mu, 1e-9 * K);
    EXPECT_EQ(m.directions.size(), dim == 3 ? 6u : 2u);
    for (const auto& d : m.directions) EXPECT_NEAR(d.modulus, mu, 1e-9 * K) << d.name;
    EXPECT_FALSE(m.has_negative);
    // A soft simple shear in the last plane: it is the softest direction and it is flagged.
    C(n - 1, n - 1) = -0.1 * mu;
    m = moduli_of(C, dim);
    EXPECT_TRUE(m.has_negative);
    EXPECT_NEAR(m.min_shear, -0.1 * mu, 1e-9 * K);
    EXPECT_EQ(m.directions.back().name, "simple xy");
  }
}
