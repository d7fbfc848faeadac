// Linear response of small jammed random packings (frictionless
// preparation, fresh springs for the moduli as in the paper): symmetries of the
// tensors, relaxation lowers the moduli, the affine part equals the engine's
// instantaneous stress change, and the paper's central finding (K barely
// depends on alpha, mu drops strongly towards alpha = 0).
#include <gtest/gtest.h>

#include <cmath>

#include "measure/theory_inputs.h"
#include "response/linear_response.h"
#include "response_support.h"
#include "theory/single_particle.h"

using namespace granpack;
using granpack::testing::jammed_packing;
using granpack::testing::JammedPacking;

namespace {

// N = 250 bidisperse glass spheres at p ~ 1 MPa (3D), N = 200 disks at
// p ~ 200 N/m (2D: similar overlaps xi/R ~ 1e-3), FIRE to an
// unbalanced-force ratio below 1e-9 (the response assumes force balance).
const JammedPacking& packing(int dim) {
  static const JammedPacking p3 = jammed_packing(250, 3, 0.645, 1e6, 3);
  static const JammedPacking p2 = jammed_packing(200, 2, 0.84, 200.0, 3);
  return dim == 3 ? p3 : p2;
}

LinearResponse respond(int dim, double alpha) {
  LinearResponseOptions o;
  o.alpha = alpha;
  return linear_response(packing(dim).system, o);
}

// (stress step of the engine)/h, tension positive, fresh springs, grains held affine.
VoigtMatrix engine_affine_B(const System& reference, double h) {
  const int dim = reference.dim(), n = voigt_size(dim);
  auto stepped = [&](const Mat3& e) {
    System s = reference;
    s.clear_history();
    for (auto& x : s.particles().position) x = (Mat3::Identity() + e) * x;
    s.cell().deform(e);
    StepIncrement inc;
    inc.dt = 1.0;
    inc.strain = e;
    inc.has_strain = true;
    return Mat3(-s.compute_forces(inc).stress);
  };
  VoigtMatrix B(n, n);
  for (int J = 0; J < n; ++J) {
    const Mat3 e = h * unit_voigt_strain(dim, J);
    const Mat3 d = (stepped(e) - stepped(-e)) / (2.0 * h);
    for (int I = 0; I < n; ++I) {
      const auto [i, j] = voigt_pair(dim, I);
      B(I, J) = d(i, j);
    }
  }
  return B;
}

double min_eigenvalue(const Eigen::MatrixXd& M) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e(0.5 * (M + M.transpose()));
  return e.eigenvalues().minCoeff();
}

}  // namespace

TEST(Packing, IsBalancedAndLoaded) {
  for (int dim : {3, 2}) {
    const JammedPacking& p = packing(dim);
    std::printf("%dD: N %zu, p %.4g, unbalanced %.3g after %llu FIRE steps\n", dim, p.system.size(), p.pressure,
                p.unbalanced, static_cast<unsigned long long>(p.fire_steps));
    // The fixture's own targets (response_support.h: FIRE to 1e-9, rescaled
    // until p is within 10 % of the target), not physics: they say that the
    // packing the other tests use is the one they describe.
    EXPECT_LT(p.unbalanced, 1e-9);
    EXPECT_NEAR(p.pressure, dim == 3 ? 1e6 : 200.0, 0.1 * (dim == 3 ? 1e6 : 200.0));
  }
}

TEST(Packing, TensorSymmetriesAndSolverQuality) {
  for (int dim : {3, 2})
    for (double alpha : {0.0, 1.0}) {
      const LinearResponse r = respond(dim, alpha);
      ASSERT_TRUE(r.ok()) << r.message;
      const double scale = r.C_affine.cwiseAbs().maxCoeff();
      // Major symmetry: C = (A - f^T H^-1 f) / V with H symmetric; the
      // solve's relative residual is ~1e-14, so 1e-10 is a round-off bound.
      // (Minor symmetry is built into the Voigt form: the strains are symmetric.)
      EXPECT_LT((r.C - r.C.transpose()).cwiseAbs().maxCoeff(), 1e-10 * scale);
      EXPECT_LT((r.C_affine - r.C_affine.transpose()).cwiseAbs().maxCoeff(), 1e-12 * scale);
      // B is major-symmetric only under an isotropic prestress: its
      // antisymmetric part is exactly that of -tau_ij d_kl (voigt.h).
      const VoigtMatrix D = prestress_correction(r.stress, dim);
      EXPECT_LT(((r.B - r.B.transpose()) - (D - D.transpose())).cwiseAbs().maxCoeff(), 1e-10 * scale);
      EXPECT_LT(r.relative_residual, 1e-10);
      EXPECT_GT(r.pivot_ratio, 1e-8);
      std::printf("%dD alpha %.0f: %zu dofs, rattlers %zu, rolling %zu, spins pinned %zu, residual %.2g, pivot ratio %.3g, "
                  "max |C - C^T| / max |C| %.2g\n",
                  dim, alpha, r.dofs, r.rattlers, r.rolling_removed, r.spin_regularised, r.relative_residual,
                  r.pivot_ratio, (r.C - r.C.transpose()).cwiseAbs().maxCoeff() / scale);
    }
}

// Where the factorisation would be too costly the relaxation comes from
// conjugate gradients, to a relative residual of kResponseCgTolerance =
// 1e-10: the tensors must then equal Cholesky's. The error of C is about
// the residual times the condition number of the scaled stiffness over
// its largest eigenvalue; measured here 1.3e-12 to 2.0e-11 of max |C|
// (3D alpha 0 the largest: the softest network), 1.2e-12 on the N = 10^4
// bench packing (bench/results/2026-12-25-frictional-moduli.md). Bound
// 5e-10, 25 times the largest.
TEST(Packing, ConjugateGradientsGiveCholeskysModuli) {
  for (int dim : {3, 2})
    for (double alpha : {0.0, 1.0}) {
      LinearResponseOptions o;
      o.alpha = alpha;
      o.solver = LinearSolver::cholesky;
      const LinearResponse direct = linear_response(packing(dim).system, o);
      o.solver = LinearSolver::conjugate_gradient;
      const LinearResponse cg = linear_response(packing(dim).system, o);
      ASSERT_TRUE(direct.ok()) << direct.message;
      ASSERT_TRUE(cg.ok()) << cg.message;
      EXPECT_EQ(direct.solver, "cholesky");
      EXPECT_EQ(cg.solver, "conjugate_gradient");
      EXPECT_GT(cg.cg_iterations, 0);
      EXPECT_LT(cg.relative_residual, 2e-10);  // the tolerance, recomputed from H and q unscaled
      const double scale = direct.C.cwiseAbs().maxCoeff();
      const double difference = (cg.C - direct.C).cwiseAbs().maxCoeff() / scale;
      std::printf("%dD alpha %.0f: CG %d iterations, residual %.2g, max |C_cg - C_chol| / max |C| %.2g\n", dim, alpha,
                  cg.cg_iterations, cg.relative_residual, difference);
      EXPECT_LT(difference, 5e-10);
    }
}

TEST(Packing, RelaxationLowersTheModuli) {
  // C_affine - C = (A_rattlers + f^T H^-1 f) / V is positive semidefinite.
  // Round-off in f^T H^-1 f is ~1e-14 of C: tolerance -1e-10 max |C|.
  for (int dim : {3, 2})
    for (double alpha : {0.0, 0.5, 1.0}) {
      const LinearResponse r = respond(dim, alpha);
      ASSERT_TRUE(r.ok()) << r.message;
      const double scale = r.C_affine.cwiseAbs().maxCoeff();
      EXPECT_GT(min_eigenvalue(r.C_affine - r.C), -1e-10 * scale) << dim << "D alpha " << alpha;
      EXPECT_LE(r.B_moduli.bulk, r.B_affine_moduli.bulk);
      EXPECT_LE(r.B_moduli.shear, r.B_affine_moduli.shear);
    }
}

TEST(Packing, AffinePartEqualsTheEngineStrainStep) {
  // The affine (instantaneous, "MD AM") B against the engine's stress
  // change under +-h, h = 1e-9: the smallest overlaps in a jammed packing
  // are tiny, so h must stay below them (no contact may open or close);
  // the truncation is then (h R / xi)^2 per contact, round-off ~1e-16 p /
  // (B h) ~ 1e-10. Tolerance 1e-6 relative.
  for (int dim : {3, 2})
    for (double alpha : {0.0, 1.0}) {
      const LinearResponse r = respond(dim, alpha);
      System s = packing(dim).system;
      ContactLaw law = ContactLaw::from_material(Material{});
      law.alpha = alpha;
      if (alpha == 0.0) law.tangential = TangentialLaw::None;
      law.friction = 1e6;
      s.set_law(law);
      const VoigtMatrix fd = engine_affine_B(s, 1e-9);
      const double err = (fd - r.B_affine).cwiseAbs().maxCoeff() / r.B_affine.cwiseAbs().maxCoeff();
      EXPECT_LT(err, 1e-6) << dim << "D alpha " << alpha << "\nengine\n" << fd << "\nlinear\n" << r.B_affine;
      std::printf("%dD alpha %.0f: max |B_affine - engine| / max |B| = %.2g\n", dim, alpha, err);
    }
}

TEST(Packing, ShearModulusDropsWithoutTangentialStiffnessWhileKBarelyChanges) {
  // The paper's central finding, with loose thresholds.
  for (int dim : {3, 2}) {
    const LinearResponse r0 = respond(dim, 0.0), r1 = respond(dim, 1.0);
    ASSERT_TRUE(r0.ok()) << r0.message;
    ASSERT_TRUE(r1.ok()) << r1.message;
    const double K0 = r0.B_moduli.bulk, K1 = r1.B_moduli.bulk, mu0 = r0.B_moduli.shear, mu1 = r1.B_moduli.shear;
    std::printf("%dD, p = %.4g: alpha 0: K_B %.4g mu_B %.4g (affine %.4g %.4g, softest %.4g%s); alpha 1: K_B %.4g "
                "mu_B %.4g (affine %.4g %.4g); mu0/mu1 %.3g, |dK|/K1 %.3g; C: K %.4g mu %.4g / K %.4g mu %.4g\n",
                dim, r0.pressure, K0, mu0, r0.B_affine_moduli.bulk, r0.B_affine_moduli.shear, r0.B_moduli.min_shear,
                r0.has_negative_modulus ? ", NEGATIVE direction" : "", K1, mu1, r1.B_affine_moduli.bulk,
                r1.B_affine_moduli.shear, mu0 / mu1, std::abs(K0 - K1) / K1, r0.C_moduli.bulk, r0.C_moduli.shear,
                r1.C_moduli.bulk, r1.C_moduli.shear);
    for (const auto& d : r0.B_moduli.directions) std::printf("   alpha 0 %s: %.4g\n", d.name.c_str(), d.modulus);
    EXPECT_LT(mu0 / mu1, 0.5);
    EXPECT_LT(std::abs(K0 - K1) / K1, 0.15);
    // Wallace: K_B - K_C = p (1 - 1/D) and mu_B - mu_C = -p/2 for the
    // (nearly isotropic) prestress; exact for the isotropic projections of
    // the correction up to the stress anisotropy, which is what is left here.
    const double p = r1.pressure;
    EXPECT_NEAR(r1.B_moduli.bulk - r1.C_moduli.bulk, p * (1.0 - 1.0 / dim), 1e-9 * p);
    EXPECT_NEAR(r1.B_moduli.shear - r1.C_moduli.shear, -p / 2, 1e-9 * p);
    // The negative-modulus flag is the softest direction's sign.
    EXPECT_EQ(r0.has_negative_modulus, r0.B_moduli.min_shear < 0.0 || r0.B_moduli.bulk < 0.0);
  }
}

// The single-particle theory with its grain held (Sec. V, X = omega = 0)
// sums the same springs over the same contacts as the linear response's
// affine part, without the prestress: under pure compression the geometric
// term -F_n/r P of C sees no transverse motion, so K_affine equals K of
// C_affine, and K of B_affine exceeds it by p (1 - 1/D), 2p/3 in 3D and p/2
// in 2D (docs/linear_response.md, section 5). Two codes that share no
// assembly agree only if the 2D projection K = (C11 + C22 + 2 C12)/4 and the
// 3D one are right. The one difference is the contacts of rattlers, which
// the theory leaves out: FIRE to 1e-9 leaves them no load, so what is left
// is rounding in sums over ~1000 contacts taken in different orders
// (measured 1.1e-15 in 3D, 6.7e-16 in 2D; bound 1e-13).
TEST(Packing, SingleParticleAffineBulkIsTheAffineResponseWithoutPrestress) {
  for (int dim : {3, 2}) {
    const System& s = packing(dim).system;
    const TheoryInputs in = theory_inputs(s, Material{});
    const theory::SingleParticleModuli sp = theory::single_particle_moduli(in.grains, in.volume, 1.0, dim);
    const LinearResponse r = respond(dim, 1.0);
    ASSERT_TRUE(r.ok()) << r.message;
    const double K_C = r.C_affine_moduli.bulk, K_B = r.B_affine_moduli.bulk;
    std::printf("%dD: K_affine single-particle / C_affine - 1 = %.2e, / (B_affine - p(1 - 1/D)) - 1 = %.2e\n", dim,
                sp.bulk_affine / K_C - 1.0, sp.bulk_affine / (K_B - r.pressure * (1.0 - 1.0 / dim)) - 1.0);
    EXPECT_NEAR(sp.bulk_affine / K_C, 1.0, 1e-13) << dim;
    EXPECT_NEAR(sp.bulk_affine / (K_B - r.pressure * (1.0 - 1.0 / dim)), 1.0, 1e-13) << dim;
  }
}
