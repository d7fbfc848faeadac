// The paper's strain-step moduli (protocol/strain_step_moduli.h) on a small
// jammed packing, against the exact linear response:
// dynamic and linear agree, the affine parts are the same numbers, the
// frictionless shear modulus is the stress–strain B (Wallace) and not the
// energy's C, +d and -d agree, and K barely changes with alpha while mu
// collapses (the paper's central finding).
//
// One packing for every test: N = 300 frictionless glass at 1 MPa, prepared
// with the library's FIRE servo to an unbalanced-force ratio of 1e-9 (the
// linear response assumes force balance; at 1e-5 the residue it ignores
// shifts mu(alpha = 0) by about 2 %). Strain d = 1e-6 at alpha = 1 and
// 1e-7 at alpha = 0: the frictionless shear moduli are only ~15 p, and at
// d = 1e-6 contacts with the smallest overlaps already change, so +d and -d
// differ by about 1 % there (their mean, the central difference, does not).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "dynamics/time_step.h"
#include "protocol/strain_step_moduli.h"
#include "protocol/preparation.h"
#include "protocol/relaxation_schedule.h"
#include "response/linear_response.h"
#include "response/vibrational_modes.h"
#include "test_support.h"

namespace granpack {
namespace {

struct Measured {
  std::optional<System> packing;
  ElasticModuli dyn0, dyn1;
  LinearResponse lin0, lin1;
  RelaxationSchedule schedule0, schedule1;
};

const Measured& measured() {
  static const Measured m = [] {
    Measured r;
    const Material glass;
    r.packing.emplace(testing::gas_system(300, 3, 0.3, 7, ContactLaw::frictionless(glass)));
    System& packing = *r.packing;
    PreparationSettings p;
    p.target_pressure = 1e6;
    p.relaxer = Relaxer::Fire;
    p.time_step = paper_time_step(0.1, packing.particles().min_radius(), glass);
    p.compression_rate = 1e-5 / p.time_step;
    p.damping = {2e-3 / p.time_step, 2e-3 / p.time_step};
    p.force_tolerance = 1e-9;
    const PreparationResult prepared = prepare_packing(packing, p);
    EXPECT_TRUE(prepared.converged) << prepared.diagnosis;
    for (double alpha : {0.0, 1.0}) {
      ModuliSettings s;
      s.alpha = alpha;
      s.strains = {alpha > 0.0 ? 1e-6 : 1e-7};
      // The schedule `granpack moduli` takes by default (relaxation_schedule.h).
      const RelaxationSchedule& schedule = (alpha > 0.0 ? r.schedule1 : r.schedule0) =
          relaxation_schedule(moduli_state(packing, alpha), alpha);
      apply_schedule(schedule, s.step);
      (alpha > 0.0 ? r.dyn1 : r.dyn0) = elastic_moduli(packing, s);
      LinearResponseOptions o;
      o.alpha = alpha;
      (alpha > 0.0 ? r.lin1 : r.lin0) = linear_response(packing, o);
    }
    for (const auto* e : {&r.dyn0, &r.dyn1}) {
      const auto& lin = e->alpha > 0.0 ? r.lin1 : r.lin0;
      const auto& a = e->main();
      auto d = [](double x, double y) { return (x - y) / std::abs(y); };
      std::printf("alpha %.0f, p = %.4g Pa, d = %.0e: dynamic K %.6g mu %.6g (affine %.6g %.6g; +-d differ %.2g; softest %.3g; "
                  "%s)\n  linear B: K %.6g mu %.6g (affine %.6g %.6g), C: mu %.6g\n  (dyn - lin)/lin: K %.2g mu %.2g "
                  "K_affine %.2g mu_affine %.2g; (mu - mu_B)/(mu_C - mu_B) = %.3g\n",
                  e->alpha, e->pressure, a.strain, a.relaxed.bulk, a.relaxed.shear, a.affine.bulk, a.affine.shear,
                  a.plus_minus_difference, a.relaxed.min_shear, e->has_negative ? "negative flagged" : "none negative",
                  lin.B_moduli.bulk, lin.B_moduli.shear, lin.B_affine_moduli.bulk, lin.B_affine_moduli.shear, lin.C_moduli.shear,
                  d(a.relaxed.bulk, lin.B_moduli.bulk), d(a.relaxed.shear, lin.B_moduli.shear),
                  d(a.affine.bulk, lin.B_affine_moduli.bulk), d(a.affine.shear, lin.B_affine_moduli.shear),
                  (a.relaxed.shear - lin.B_moduli.shear) / (lin.C_moduli.shear - lin.B_moduli.shear));
    }
    return r;
  }();
  return m;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(Moduli, RelaxationsConverge) {
  const Measured& m = measured();
  EXPECT_TRUE(m.dyn0.converged);
  EXPECT_TRUE(m.dyn1.converged);
  ASSERT_TRUE(m.lin0.ok()) << m.lin0.message;
  ASSERT_TRUE(m.lin1.ok()) << m.lin1.message;
}

TEST(Moduli, DynamicAgreesWithLinearResponse) {
  const Measured& m = measured();
  // Measured on this packing with the default schedule (deterministic: the
  // same bits on any thread count): alpha = 1, K 2.3e-7 and mu 3.9e-7;
  // alpha = 0, K 7e-9 and mu 8e-6 (its soft shear modes relax slowest; the
  // stress test of strain_step.h leaves about the relative tolerance, 1e-5,
  // of the stress change). Bounds about 10x the measured: 4e-6 (alpha = 1),
  // 1e-7 on K (alpha = 0); on mu at alpha = 0, 3e-5, 3x that promise.
  EXPECT_LT(rel(m.dyn1.main().relaxed.bulk, m.lin1.B_moduli.bulk), 4e-6);
  EXPECT_LT(rel(m.dyn1.main().relaxed.shear, m.lin1.B_moduli.shear), 4e-6);
  EXPECT_LT(rel(m.dyn0.main().relaxed.bulk, m.lin0.B_moduli.bulk), 1e-7);
  EXPECT_LT(rel(m.dyn0.main().relaxed.shear, m.lin0.B_moduli.shear), 3e-5);
  // Every direction, not only the averages (simple and pure shears):
  // measured at most 1.6e-6 (alpha = 1); bound 2e-5.
  const auto& dirs = m.dyn1.main().relaxed.directions;
  double worst = 0.0;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    worst = std::max(worst, rel(dirs[k].modulus, m.lin1.B_moduli.directions[k].modulus));
    EXPECT_LT(rel(dirs[k].modulus, m.lin1.B_moduli.directions[k].modulus), 2e-5) << dirs[k].name;
  }
  std::printf("alpha 1: largest relative difference over the shear directions %.2g\n", worst);
}

// The default schedule comes from the network's spectrum: dt omega_max =
// 0.2 with omega_max the top of the whole (dense) spectrum, which Lanczos
// on D gives as well, and gamma = 2 omega_min (critical damping of the
// slowest mode), under which every mode decays at least at omega_min, so a
// relaxation by a factor 1e5 (the relative tolerance) takes about
// ln(1e5) / (omega_min dt) steps.
TEST(Moduli, RelaxationScheduleComesFromTheSpectrum) {
  const Measured& m = measured();
  for (const double alpha : {0.0, 1.0}) {
    const RelaxationSchedule& s = alpha > 0.0 ? m.schedule1 : m.schedule0;
    const System state = moduli_state(*m.packing, alpha);
    ModesOptions dense;
    dense.alpha = alpha;
    dense.method = ModesMethod::dense;
    const VibrationalModes whole = vibrational_modes(state, dense);
    ModesOptions lanczos = dense;
    lanczos.method = ModesMethod::lanczos;
    lanczos.count = 4;
    lanczos.highest = true;
    const VibrationalModes low = vibrational_modes(state, lanczos);
    ASSERT_TRUE(low.converged) << low.message;
    // Both are Ritz values of one symmetric matrix, converged to 1e-6 (Lanczos) and round-off (dense).
    EXPECT_LT(rel(low.highest_eigenvalue, whole.highest_eigenvalue), 1e-6);
    EXPECT_EQ(s.omega_max_source, "network (Lanczos)");
    EXPECT_LT(rel(s.omega_max, std::sqrt(whole.highest_eigenvalue)), 1e-6);
    EXPECT_LT(rel(s.time_step * s.omega_max, kRelaxationStepTimesFrequency), 1e-12);
    ASSERT_TRUE(s.omega_min);
    const double lowest = std::sqrt(whole.eigenvalues(static_cast<Eigen::Index>(whole.zero_modes)));
    EXPECT_LT(rel(*s.omega_min, lowest), 1e-6);
    EXPECT_DOUBLE_EQ(s.damping.translational, 2.0 * *s.omega_min);
    const ElasticModuli& e = alpha > 0.0 ? m.dyn1 : m.dyn0;
    const double predicted = std::log(1e5) / (*s.omega_min * s.time_step);
    // Measured 0.98-1.6x the prediction (the stress test and the modes'
    // initial content add to it); bounds 0.8x and 2x.
    for (const TestResult& t : e.main().tests) {
      const double per_relaxation = static_cast<double>(t.steps) / 2.0;
      std::printf("alpha %.0f %s: %.0f steps per relaxation, predicted %.0f\n", alpha, t.name.c_str(), per_relaxation, predicted);
      EXPECT_GT(per_relaxation, 0.8 * predicted) << t.name;
      EXPECT_LT(per_relaxation, 2.0 * predicted) << t.name;
    }
  }
}

// Where tangential forces act, a strain step relaxes until the torques are
// balanced too (the linear response it must match is balanced in both):
// the affine step of a simple shear loads fresh springs, so it leaves
// torques; the relaxation ends with the force ratio and the torque ratio
// both below the tolerance, which is set from the larger of the two right
// after the step. Without tangential forces there is no torque at all.
TEST(Moduli, RelaxationsBalanceTorquesWhereTangentialForcesAct) {
  const Measured& m = measured();
  for (const auto& t : m.dyn0.main().tests) EXPECT_EQ(t.torque_ratio, 0.0) << t.name;
  for (const auto& t : m.dyn1.main().tests) EXPECT_GT(t.torque_ratio, 0.0) << t.name;
  StrainStepSettings s;
  s.time_step = paper_time_step(0.1, m.packing->particles().min_radius(), Material{});
  s.damping = default_moduli_damping(1.0, s.time_step);
  Mat3 shear = Mat3::Zero();
  shear(0, 1) = shear(1, 0) = 1e-6;
  const StrainStepResult r = strain_step(moduli_state(*m.packing, 1.0), shear, s);
  std::printf("simple xy, alpha 1: after the step force %.3g torque %.3g; relaxed force %.3g torque %.3g (tolerance %.3g, "
              "%llu steps)\n", r.unbalanced_after_step, r.torque_after_step, r.unbalanced_final, r.torque_final, r.tolerance,
              static_cast<unsigned long long>(r.steps));
  ASSERT_TRUE(r.converged);
  EXPECT_GT(r.torque_after_step, 0.0);
  EXPECT_DOUBLE_EQ(r.tolerance, s.relative_tolerance * std::max(r.unbalanced_after_step, r.torque_after_step));
  EXPECT_LT(r.torque_final, r.tolerance);
  EXPECT_LT(r.unbalanced_final, r.tolerance);
}

TEST(Moduli, AffineEqualsLinearAffine) {
  // The affine step and B_affine are the same first derivative; the step is
  // a central difference at d, so they differ by O(d^2) and round-off of
  // stress changes ~1e-4 p, plus the contacts whose overlap is not much
  // larger than the step (their Hertz force is far from quadratic there).
  // Measured on this packing: moduli 1e-7 .. 2e-7, the largest matrix
  // element 2.0e-6 (alpha = 1; on the packing of an earlier preparation
  // path 9e-8). Bounds: 1e-6 on the moduli, 5e-6 (2.5x) on the matrix.
  const Measured& m = measured();
  for (const auto& pair : {std::pair{&m.dyn0, &m.lin0}, std::pair{&m.dyn1, &m.lin1}}) {
    const VoigtMatrix& a = pair.first->main().B_affine;
    const VoigtMatrix& b = pair.second->B_affine;
    EXPECT_LT((a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff(), 5e-6) << "alpha " << pair.first->alpha;
    EXPECT_LT(rel(pair.first->main().affine.bulk, pair.second->B_affine_moduli.bulk), 1e-6);
    EXPECT_LT(rel(pair.first->main().affine.shear, pair.second->B_affine_moduli.shear), 1e-6);
  }
}

TEST(Moduli, FrictionlessShearIsBNotC) {
  // mu_C - mu_B = p/2 exactly (Wallace); at 1 MPa that is ~3 % of mu(alpha = 0).
  // Measured: (mu - mu_B) / (mu_C - mu_B) = -2e-4 here, 0.04 on the CLI's seed-1
  // packing; bound 0.1 (C would give 1).
  const Measured& m = measured();
  const double mu = m.dyn0.main().relaxed.shear;
  const double mu_B = m.lin0.B_moduli.shear, mu_C = m.lin0.C_moduli.shear;
  EXPECT_NEAR(mu_C - mu_B, 0.5 * m.lin0.pressure, 1e-6 * mu_C);
  EXPECT_LT(std::abs(mu - mu_B), 0.1 * std::abs(mu_C - mu_B)) << "dynamic " << mu << " B " << mu_B << " C " << mu_C;
  // Softest shear: the sign the linear response finds is the one the steps find (flagged, not clipped).
  if (std::abs(m.lin0.B_moduli.min_shear) > 0.2 * mu_B) {
    EXPECT_EQ(m.dyn0.main().relaxed.min_shear < 0.0, m.lin0.B_moduli.min_shear < 0.0);
    EXPECT_EQ(m.dyn0.has_negative, m.lin0.has_negative_modulus);
  }
}

TEST(Moduli, PlusAndMinusAgreeInTheLinearWindow) {
  // |X(+d) - X(-d)| / X over K and mu. alpha = 1 at d = 1e-6: measured
  // 3.7e-4 (the quadratic term of the response), bound 1e-3; single
  // directions up to 1.3e-3 (uniaxial zz; one direction carries more of
  // the quadratic term than the average; 2.5x the measured), bound 3e-3.
  // alpha = 0 at d = 1e-7: measured
  // 1.1e-4; the soft shears feel contact changes first (about 1 % at
  // d = 1e-6), bound 1 %.
  const Measured& m = measured();
  EXPECT_LT(m.dyn1.main().plus_minus_difference, 1e-3);
  EXPECT_LT(m.dyn0.main().plus_minus_difference, 1e-2);
  for (const auto& t : m.dyn1.main().tests) EXPECT_LT(rel(t.plus, t.minus), 3e-3) << t.name;
}

TEST(Moduli, ShearCollapsesWithoutTangentialStiffness) {
  // The paper's central finding; loose thresholds on purpose.
  const Measured& m = measured();
  const double K0 = m.dyn0.main().relaxed.bulk, K1 = m.dyn1.main().relaxed.bulk;
  EXPECT_LT(m.dyn0.main().relaxed.shear / m.dyn1.main().relaxed.shear, 0.5);
  EXPECT_LT(std::abs(K0 - K1) / K1, 0.15);
  // Relaxation lowers the moduli; the affine bulk modulus does not depend on alpha.
  EXPECT_LT(m.dyn1.main().relaxed.shear, m.dyn1.main().affine.shear);
  EXPECT_LT(rel(m.dyn0.main().affine.bulk, m.dyn1.main().affine.bulk), 1e-3);
}

TEST(Moduli, MicroslipBarelyChangesTheShearModulus) {
  // Appendix A: the Mindlin–Deresiewicz law softens a contact by
  // theta = (1 - T / (mu_f N))^(1/3) ~ 1 - T / (3 mu_f N). A simple shear
  // d = 1e-6 loads fresh springs to T / N ~ (k_t / k_n) d R / xi ~ 1e-3 at
  // 1 MPa (xi / R ~ 1e-3), so with mu_f = 0.3 the shear modulus should move
  // down by ~0.1 %, and it does: measured -1.15e-3. Bounds: a fall between
  // 4e-4 and 3e-3 (the estimate within a factor 2.5 either way; the law
  // must really be in use). The same packing and mu_f with the no-slip law
  // is the reference.
  const Measured& m = measured();
  StrainStepSettings s;
  s.time_step = paper_time_step(0.1, m.packing->particles().min_radius(), Material{});
  s.damping = default_moduli_damping(1.0, s.time_step);
  Mat3 shear = Mat3::Zero();
  shear(0, 1) = shear(1, 0) = 1e-6;
  double mu[2];
  for (int k = 0; k < 2; ++k) {
    const System state =
        moduli_state(*m.packing, ModuliLaw{1.0, k == 0 ? TangentialLaw::Mindlin : TangentialLaw::Microslip, 0.3});
    double sum = 0.0;
    for (int sign : {1, -1}) {
      const StrainStepResult r = strain_step(state, sign * shear, s);
      ASSERT_TRUE(r.converged);
      sum += sign * -(r.stress_relaxed - r.stress_before)(0, 1);  // tension positive
    }
    mu[k] = sum / (2.0 * 2e-6);
  }
  std::printf("simple xy, mu_f 0.3: no-slip mu %.6g, microslip mu %.6g Pa (%.3g relative)\n", mu[0], mu[1],
              (mu[1] - mu[0]) / mu[0]);
  EXPECT_LT(mu[1], mu[0]);  // microslip only softens
  EXPECT_LT(rel(mu[1], mu[0]), 3e-3);
  EXPECT_GT(rel(mu[1], mu[0]), 4e-4);
}

}  // namespace
}  // namespace granpack
