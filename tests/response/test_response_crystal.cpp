// Linear response of crystals, where everything is known in closed form
// (docs/linear_response.md §7): an FCC crystal of equal Hertz–Mindlin
// spheres has no non-affine relaxation and C11, C12, C44 given by sums over
// its 12 neighbour directions; its B matches the engine's stress change
// under an affine strain step. A simple cubic crystal is not rigid
// (frictionless: unstable sliding planes; frictional: counter-rotating
// "gear" modes), and a dilute gas has no network: both are reported, not
// turned into numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "core/random_gas.h"
#include "dynamics/time_step.h"
#include "protocol/strain_step_moduli.h"
#include "response/linear_response.h"
#include "response_support.h"

using namespace granpack;
using granpack::testing::fcc_crystal;
using granpack::testing::simple_cubic;

namespace {

constexpr double kR = 0.1e-3;          // grain radius [m]
constexpr double kOverlapRatio = 1e-3;  // xi / R, a loaded state (p of a few MPa)

struct FccClosedForm {
  double C11, C12, C44, p;
};

// docs/linear_response.md §7: with lattice constant a, r = a / sqrt 2,
//   C11 = (2/a)(k_N + k_T - F/r), C12 = (1/a)(k_N - k_T + F/r),
//   C44 = (1/a)(k_N + k_T - F/r),  p = 4 sqrt(2) F / a^2.
FccClosedForm fcc_closed_form(const ContactLaw& law, double alpha) {
  const double xi = kR * kOverlapRatio;
  const double r = 2.0 * kR - 2.0 * xi;
  const double a = std::sqrt(2.0) * r;
  const double F = (2.0 / 3.0) * law.k_n * std::sqrt(kR * xi) * xi;
  const double kN = 0.5 * law.k_n * std::sqrt(kR * xi);
  const double kT = 0.5 * alpha * law.k_t * std::sqrt(kR * xi);
  const double g = F / r;
  return {2.0 / a * (kN + kT - g), 1.0 / a * (kN - kT + g), 1.0 / a * (kN + kT - g), 4.0 * std::sqrt(2.0) * F / (a * a)};
}

// Stress (tension positive) after an affine step e of the whole system,
// fresh springs: the engine's instantaneous response (point B of Fig. 8).
Mat3 stepped_stress(const System& reference, const Mat3& e) {
  System s = reference;
  s.clear_history();
  for (auto& x : s.particles().position) x = (Mat3::Identity() + e) * x;
  s.cell().deform(e);
  StepIncrement inc;
  inc.dt = 1.0;  // no velocities and no damping: only the strain increment moves the springs
  inc.strain = e;
  inc.has_strain = true;
  return -s.compute_forces(inc).stress;
}

// B_IJ by central differences of the engine's stress, strain amplitude h.
VoigtMatrix engine_affine_B(const System& s, double h) {
  const int dim = s.dim(), n = voigt_size(dim);
  VoigtMatrix B(n, n);
  for (int J = 0; J < n; ++J) {
    const Mat3 e = h * unit_voigt_strain(dim, J);
    const Mat3 d = (stepped_stress(s, e) - stepped_stress(s, -e)) / (2.0 * h);
    for (int I = 0; I < n; ++I) {
      const auto [i, j] = voigt_pair(dim, I);
      B(I, J) = d(i, j);
    }
  }
  return B;
}

}  // namespace

TEST(FccCrystal, NoRelaxationAndClosedFormModuli) {
  const ContactLaw law = ContactLaw::from_material(Material{});
  for (double alpha : {0.0, 0.5, 1.0}) {
    System s = fcc_crystal(3, kR, kOverlapRatio, law);
    ASSERT_EQ(s.last_forces().contacts, 6u * s.size());
    LinearResponseOptions o;
    o.alpha = alpha;
    const LinearResponse r = linear_response(s, o);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.rattlers, 0u);
    const FccClosedForm cf = fcc_closed_form(law, alpha);
    const double scale = cf.C11;
    // Relaxed == affine: by inversion symmetry the affine forces cancel on
    // every grain (and the torques, since sum_n n x e n = 0 for a cubic
    // fabric); what is left is round-off of sums of ~1e5 N/m terms, 1e-10 relative.
    EXPECT_LT((r.C - r.C_affine).cwiseAbs().maxCoeff(), 1e-10 * scale) << "alpha " << alpha;
    // Closed form, cubic symmetry, no other entries; the only error is
    // round-off in the sums (1e-12 relative).
    const double tol = 1e-12 * scale;
    for (int I = 0; I < 3; ++I) {
      EXPECT_NEAR(r.C(I, I), cf.C11, tol);
      EXPECT_NEAR(r.C(I + 3, I + 3), cf.C44, tol);
      for (int J = 0; J < 3; ++J)
        if (J != I) {
          EXPECT_NEAR(r.C(I, J), cf.C12, tol);
        }
      for (int J = 3; J < 6; ++J) {
        EXPECT_NEAR(r.C(I, J), 0.0, tol);
        if (J != I + 3) {
          EXPECT_NEAR(r.C(I + 3, J), 0.0, tol);
        }
      }
    }
    EXPECT_NEAR(r.pressure, cf.p, 1e-12 * cf.p);
    // Wallace: B11 = C11, B12 = C12 + p, B44 = C44 - p/2; K_B = K_C + 2p/3, mu_B = mu_C - p/2.
    EXPECT_NEAR(r.B(0, 0), cf.C11, tol);
    EXPECT_NEAR(r.B(0, 1), cf.C12 + cf.p, tol);
    EXPECT_NEAR(r.B(3, 3), cf.C44 - cf.p / 2, tol);
    EXPECT_NEAR(r.B_moduli.bulk, r.C_moduli.bulk + 2.0 * cf.p / 3.0, tol);
    EXPECT_NEAR(r.B_moduli.shear, r.C_moduli.shear - cf.p / 2.0, tol);
    // K_C = 4 k_N / (3 a): independent of alpha and of the prestress.
    const double xi = kR * kOverlapRatio;
    const double a = std::sqrt(2.0) * (2.0 * kR - 2.0 * xi);
    EXPECT_NEAR(r.C_moduli.bulk, 4.0 * 0.5 * law.k_n * std::sqrt(kR * xi) / (3.0 * a), tol);
    // per-direction: three simple shears C44, three pure shears (C11 - C12)/2
    ASSERT_EQ(r.B_moduli.directions.size(), 6u);
    EXPECT_FALSE(r.has_negative_modulus);
    std::printf("FCC alpha %.1f: C11 %.6g C12 %.6g C44 %.6g Pa, p %.6g Pa; K_B %.6g mu_B %.6g (min %.6g)\n", alpha,
                r.C(0, 0), r.C(0, 1), r.C(3, 3), r.pressure, r.B_moduli.bulk, r.B_moduli.shear, r.B_moduli.min_shear);
  }
}

TEST(FccCrystal, BMatchesTheEngineStressUnderAStrainStep) {
  // The stress–strain coefficients B are what the dynamic method measures.
  // For FCC the affine step is already the relaxed state, so the engine's
  // instantaneous stress change under +-h must give B (all 36 entries).
  // h = 1e-7 << xi/R = 1e-3: the central difference is off by
  // O((h R / xi)^2) = 1e-8; round-off is 1e-16 p / (B h) ~ 1e-12.
  const ContactLaw law = ContactLaw::from_material(Material{});
  System s = fcc_crystal(2, kR, kOverlapRatio, law);
  LinearResponseOptions o;
  o.alpha = 1.0;
  const LinearResponse r = linear_response(s, o);
  ASSERT_TRUE(r.ok()) << r.message;
  const VoigtMatrix fd = engine_affine_B(s, 1e-7);
  const double scale = r.B.cwiseAbs().maxCoeff();
  EXPECT_LT((fd - r.B).cwiseAbs().maxCoeff(), 1e-6 * scale) << "engine\n" << fd << "\nlinear\n" << r.B;
  EXPECT_LT((fd - r.B_affine).cwiseAbs().maxCoeff(), 1e-6 * scale);
  // The energy Hessian C would be off by the prestress p (order 1e-3 of C11 here).
  EXPECT_GT((fd - r.C).cwiseAbs().maxCoeff(), 0.5 * r.pressure);
}

TEST(FccCrystal, RattlerIsRemovedAndRelaxationLowersTheModuli) {
  // Shrinking one grain so it touches nobody makes it a rattler; its twelve
  // neighbours lose a contact and relax non-affinely around the vacancy.
  const ContactLaw law = ContactLaw::from_material(Material{});
  System s = fcc_crystal(3, kR, kOverlapRatio, law);
  s.particles().radius[0] = 0.8 * kR;
  prime_forces(s);
  for (double alpha : {0.0, 1.0}) {
    LinearResponseOptions o;
    o.alpha = alpha;
    const LinearResponse r = linear_response(s, o);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.rattlers, 1u);
    EXPECT_EQ(r.network_grains, s.size() - 1);
    const Eigen::MatrixXd diff = r.C_affine - r.C;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (diff + diff.transpose()));
    EXPECT_GT(eig.eigenvalues().maxCoeff(), 1e-6 * r.C(0, 0)) << "the vacancy relaxes";
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-10 * r.C(0, 0));
  }
}

TEST(Floppy, SimpleCubicFrictionlessIsIndefinite) {
  // Frictionless SC under compression: sliding a plane of grains over its
  // neighbours meets only the prestress term -F_n/r, a negative stiffness.
  System s = simple_cubic(4, kR, kOverlapRatio, ContactLaw::frictionless(Material{}));
  const LinearResponse r = linear_response(s);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, ResponseStatus::not_positive_definite) << r.message;
  EXPECT_GT(r.negative_pivots, 0) << r.message;  // unstable, not merely floppy
  EXPECT_TRUE(std::isnan(r.B(0, 0)));
  EXPECT_TRUE(std::isnan(r.B_moduli.shear));
  EXPECT_FALSE(std::isnan(r.B_affine(0, 0)));  // the affine part needs no solve
  std::printf("SC frictionless: %s: %s\n", to_string(r.status), r.message.c_str());
}

TEST(Floppy, SimpleCubicFrictionalHasGearModes) {
  // With tangential springs SC still has zero modes: grains counter-rotating
  // in a checkerboard (like gears) move no contact point. Singular, not a number.
  System s = simple_cubic(4, kR, kOverlapRatio, ContactLaw::from_material(Material{}));
  const LinearResponse r = linear_response(s);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.status == ResponseStatus::not_positive_definite || r.status == ResponseStatus::ill_conditioned)
      << to_string(r.status);
  EXPECT_TRUE(std::isnan(r.C(3, 3)));
  if (r.status == ResponseStatus::not_positive_definite) {
    EXPECT_EQ(r.negative_pivots, 0) << r.message;  // floppy, not unstable: friction holds the planes
    EXPECT_GT(r.zero_pivots, 0) << r.message;
  }
  std::printf("SC frictional: %s: %s\n", to_string(r.status), r.message.c_str());
}

TEST(Floppy, DiluteGasHasNoNetwork) {
  // Random overlapping grains at phi = 0.1: a few isolated contacts, every
  // grain is a rattler under either rule.
  GasSpec spec;
  spec.n = 300;
  spec.packing_fraction = 0.1;
  Random rng(5);
  Gas g = random_gas(spec, Material{}, rng);
  System s(g.cell, std::move(g.particles), ContactLaw::from_material(Material{}), 1e-5);
  prime_forces(s);
  ASSERT_GT(s.last_forces().contacts, 0u);
  for (double alpha : {0.0, 1.0}) {
    LinearResponseOptions o;
    o.alpha = alpha;
    const LinearResponse r = linear_response(s, o);
    EXPECT_EQ(r.status, ResponseStatus::no_rigid_network) << r.message;
    EXPECT_TRUE(std::isnan(r.B_moduli.bulk));
    std::printf("dilute gas alpha %.0f: %s (%zu contacts)\n", alpha, r.message.c_str(), r.contacts);
  }
}

TEST(FccCrystal, DynamicMethodRelaxesNothingAndMatchesTheClosedForm) {
  // The paper's strain steps (protocol/strain_step_moduli.h) on FCC: the affine
  // forces cancel on every grain, so the relaxation has nothing to do
  // (relaxed = affine), and the measured B is the closed form's
  // (B11 = C11, B12 = C12 + p, B44 = C44 - p/2). d = 1e-7 << xi/R = 1e-3:
  // the central difference is off by O((d R / xi)^2) = 1e-8, so 1e-7 of C11.
  const ContactLaw law = ContactLaw::from_material(Material{});
  for (double alpha : {0.0, 1.0}) {
    const System s = fcc_crystal(2, kR, kOverlapRatio, law);
    ModuliSettings settings;
    settings.alpha = alpha;
    settings.strains = {1e-7};
    settings.step.time_step = paper_time_step(0.1, kR, Material{});
    settings.step.damping = default_moduli_damping(alpha, settings.step.time_step);
    const ElasticModuli e = elastic_moduli(s, settings);
    ASSERT_TRUE(e.converged);
    const AmplitudeResult& m = e.main();
    const FccClosedForm cf = fcc_closed_form(law, alpha);
    const double tol = 1e-7 * cf.C11;
    EXPECT_LT((m.B - m.B_affine).cwiseAbs().maxCoeff(), tol) << "alpha " << alpha;
    for (int I = 0; I < 3; ++I) {
      EXPECT_NEAR(m.B(I, I), cf.C11, tol);
      EXPECT_NEAR(m.B(I + 3, I + 3), cf.C44 - cf.p / 2, tol);
      for (int J = 0; J < 3; ++J) {
        if (J != I) {
          EXPECT_NEAR(m.B(I, J), cf.C12 + cf.p, tol);
        }
      }
    }
    std::printf("FCC dynamic alpha %.0f: max |B - B_affine| / C11 = %.2e, B11 %.6g B44 %.6g Pa\n", alpha,
                (m.B - m.B_affine).cwiseAbs().maxCoeff() / cf.C11, m.B(0, 0), m.B(3, 3));
  }
}
