// The default preparation (docs/preparation.md "Default: enthalpy minimisation"):
// FIRE on H = U + p_t V from the gas, the Newton polish of frictionless
// packings, frictional packings balanced in force and torque, and the
// verdict that never calls a state without a backbone balanced. N <= 150
// keeps it cheap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "dynamics/time_step.h"
#include "measure/equilibrium.h"
#include "measure/packing_measures.h"
#include "protocol/enthalpy_minimization.h"
#include "protocol/newton_polish.h"
#include "protocol/preparation.h"
#include "protocol/relaxation.h"
#include "response/shifted_solve.h"
#include "test_support.h"

namespace granpack {
namespace {

constexpr double kPressure = 1e5;

PreparationSettings fire_settings(const System& s, double p) {
  PreparationSettings ps;
  ps.target_pressure = p;
  ps.relaxer = Relaxer::Fire;
  ps.time_step = paper_time_step(0.1, s.particles().min_radius(), Material{});
  ps.compression_rate = 1e-5 / ps.time_step;
  ps.force_tolerance = 1e-10;  // the Newton polish's target
  ps.pressure_tolerance = 1e-8;
  return ps;
}

// 150 grains relaxed by FIRE alone to a force ratio of 1e-6: where the polish starts.
System fire_relaxed_packing() {
  System s = testing::dilute_gas_system(150, 3, 4, ContactLaw::frictionless(Material{}));
  PreparationSettings ps = fire_settings(s, kPressure);
  ps.newton_polish = false;
  ps.force_tolerance = 1e-6;
  ps.pressure_tolerance = 1e-4;
  const PreparationResult r = prepare_packing(s, ps);
  EXPECT_TRUE(r.converged) << r.diagnosis;
  return s;
}

double shear_deviation(const Mat3& stress, double p, int dim) {
  double worst = 0.0;
  for (int a = 0; a < dim; ++a)
    for (int b = 0; b < dim; ++b) worst = std::max(worst, std::abs(stress(a, b) - (a == b ? p : 0.0)));
  return worst / p;
}

// The stall test of protocol/enthalpy_minimization.h: at its round-off
// floor FIRE cannot reach a tolerance of 1e-30, so the mean force ratio of
// one window is not half that of the one before and the run stops as
// stalled after two windows (plus the checks' grid); without the test it
// spends its budget. Above the ceiling a stall is not taken.
TEST(EnthalpyPreparation, FireStallsWhereItsWindowMeanStopsFalling) {
  System s = testing::dilute_gas_system(150, 3, 4, ContactLaw::frictionless(Material{}));
  PreparationSettings ps = fire_settings(s, kPressure);
  ASSERT_TRUE(prepare_packing(s, ps).converged);
  EnthalpyMinimizationSettings ms;
  ms.fire.target_pressure = kPressure;
  ms.fire.time_step = ps.time_step;
  ms.fire.max_strain_rate = ps.compression_rate;
  ms.force_tolerance = 1e-30;
  ms.max_iterations = 20000;
  constexpr std::uint64_t kWindow = 2000;
  System without = s;
  const EnthalpyMinimizationResult budget = minimize_enthalpy(without, ms);
  EXPECT_FALSE(budget.converged || budget.stalled);
  EXPECT_EQ(budget.iterations, ms.max_iterations);
  ms.stall_window = kWindow;
  ms.stall_ceiling = 1e-3;
  System with = s;
  const EnthalpyMinimizationResult stalled = minimize_enthalpy(with, ms);
  EXPECT_TRUE(stalled.stalled) << stalled.diagnosis;
  EXPECT_FALSE(stalled.converged);
  // The first window has no predecessor: the earliest stall ends the second.
  EXPECT_GE(stalled.iterations, 2 * kWindow);
  EXPECT_LE(stalled.iterations, 2 * kWindow + 2 * ms.check_interval);
  ms.stall_ceiling = 1e-14;  // below the floor (about 1e-11 here): never stalled
  System above = s;
  EXPECT_FALSE(minimize_enthalpy(above, ms).stalled);
}

TEST(EnthalpyPreparation, NewtonPolishReachesTheStatedResidualInFewIterations) {
  System s = fire_relaxed_packing();  // then the polish by hand
  NewtonSettings ns;
  ns.target_pressure = kPressure;
  const NewtonResult nr = newton_polish(s, ns);
  ASSERT_TRUE(nr.converged) << nr.diagnosis;
  // Newton converges quadratically from 1e-6: 2-4 iterations are measured;
  // 10 leaves room for a line-search halving or a contact that opens.
  EXPECT_LE(nr.iterations.size(), 10u);
  const PackingMeasures m = measure_packing(s);
  EXPECT_LE(m.unbalanced_force_ratio, std::max(1e-10, nr.floor));
  EXPECT_LE(std::abs(m.pressure - kPressure) / kPressure, 1e-8);
}

// Conjugate gradients (response/shifted_solve.h) solve a positive-definite
// matrix, several right-hand sides at once, and report an indefinite one as
// no solution: on diag(2, 1, -1) the third direction has negative
// curvature from the first iteration on, and a right-hand side without it
// is solved exactly in two iterations (two distinct eigenvalues).
TEST(ShiftedSolve, ConjugateGradientsSolveOrRefuseIndefinite) {
  Eigen::SparseMatrix<double> A(3, 3);
  A.insert(0, 0) = 2.0;
  A.insert(1, 1) = 1.0;
  A.insert(2, 2) = -1.0;
  A.makeCompressed();
  ShiftedSolveSettings settings;
  settings.solver = LinearSolver::conjugate_gradient;
  settings.cg_tolerance = 1e-12;
  ShiftedSolver solver(A, 3, settings);
  Eigen::MatrixXd B(3, 2);
  B << 2.0, 0.0, 1.0, 3.0, 0.0, 0.0;
  const std::optional<Eigen::MatrixXd> X = solver.solve(0.0, B);
  ASSERT_TRUE(X.has_value());
  EXPECT_NEAR((*X)(0, 0), 1.0, 1e-14);
  EXPECT_NEAR((*X)(1, 0), 1.0, 1e-14);
  EXPECT_NEAR((*X)(1, 1), 3.0, 1e-14);
  EXPECT_EQ(solver.cg_iterations(), 2);
  EXPECT_FALSE(solver.cg_curvature_failed());
  B(2, 0) = 1.0;
  EXPECT_FALSE(solver.solve(0.0, B).has_value());
  EXPECT_TRUE(solver.cg_curvature_failed());
  EXPECT_TRUE(solver.solve(1.5, B).has_value());  // A + 1.5 I is positive definite
}

// The two linear solves of the polish (response/shifted_solve.h) are two
// independent methods for the same Newton step: from the same state they
// must reach the same minimum.
TEST(EnthalpyPreparation, ConjugateGradientPolishMatchesCholesky) {
  const System start = fire_relaxed_packing();
  std::vector<System> polished;
  std::vector<NewtonResult> results;
  for (LinearSolver solver : {LinearSolver::cholesky, LinearSolver::conjugate_gradient}) {
    System s = start;
    NewtonSettings ns;
    ns.target_pressure = kPressure;
    ns.linear.solver = solver;
    results.push_back(newton_polish(s, ns));
    ASSERT_TRUE(results.back().converged) << linear_solver_name(solver) << ": " << results.back().diagnosis;
    for (const NewtonIteration& it : results.back().iterations) {
      EXPECT_EQ(it.solver, solver);
      EXPECT_EQ(it.cg_iterations > 0, solver == LinearSolver::conjugate_gradient);
    }
    polished.push_back(std::move(s));
  }
  // The inexact steps may cost CG one Newton iteration more.
  ASSERT_GE(results[0].iterations.size(), 1u);
  EXPECT_LE(results[1].iterations.size(), results[0].iterations.size() + 1);
  // Same minimum: a residual force ratio of 1e-10 leaves a grain about
  // 1e-10 f / k ~ 1e-10 xi ~ 1e-13 R from it (xi/R ~ 1e-3 at 100 kPa),
  // and the soft modes amplify a residual force by as much again or more.
  // Measured between the two (CG solving each step only as far as it
  // needs): 1.0e-13 R, and 1.03e-12 R on the packing FIRE makes since the
  // vectorised force loop changed its round-off (its softest mode is
  // softer); 2.6e-16 R with CG at a fixed relative residual of 1e-8.
  // Bound 1e-11 R: 10x the larger.
  double worst = 0.0;
  const Particles& a = polished[0].particles();
  const Particles& b = polished[1].particles();
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, polished[0].cell().minimum_image(a.position[i] - b.position[i]).norm() / a.radius[i]);
  EXPECT_LE(worst, 1e-11);
  EXPECT_NEAR(polished[0].cell().volume(), polished[1].cell().volume(), 1e-9 * polished[0].cell().volume());
}

// The automatic choice (response/shifted_solve.h) sizes the factor by
// CHOLMOD's analysis and weighs it against the available memory: Cholesky
// here, conjugate gradients where GRANPACK_MEMORY_LIMIT leaves less than
// the factor's peak.
TEST(EnthalpyPreparation, AutomaticSolverIsCholeskyWhereTheAnalysedFactorFits) {
  const System start = fire_relaxed_packing();
  NewtonSettings ns;
  ns.target_pressure = kPressure;
  System roomy = start;
  const NewtonResult fits = newton_polish(roomy, ns);
  ASSERT_TRUE(fits.converged) << fits.diagnosis;
  ASSERT_FALSE(fits.iterations.empty());
  const double factor = fits.iterations.front().factor_bytes;
  EXPECT_GT(factor, 0.0);
  for (const NewtonIteration& it : fits.iterations) EXPECT_EQ(it.solver, LinearSolver::cholesky);
  const std::string limit = std::to_string(static_cast<long long>(kCholeskyPeakOverFactor * factor / 2.0));
  ::setenv("GRANPACK_MEMORY_LIMIT", limit.c_str(), 1);
  System tight = start;
  const NewtonResult cg = newton_polish(tight, ns);
  ::unsetenv("GRANPACK_MEMORY_LIMIT");
  ASSERT_TRUE(cg.converged) << cg.diagnosis;
  for (const NewtonIteration& it : cg.iterations) {
    EXPECT_EQ(it.solver, LinearSolver::conjugate_gradient);
    EXPECT_EQ(it.factor_bytes, 0.0);
  }
}

TEST(EnthalpyPreparation, DefaultPathEndsAtEquilibriumWithABackbone) {
  for (int dim : {3, 2}) {
    System s = testing::dilute_gas_system(150, dim, 5, ContactLaw::frictionless(Material{}));
    const double p = dim == 3 ? kPressure : 10.0;  // 2D: N/m
    const PreparationResult r = prepare_packing(s, fire_settings(s, p));
    ASSERT_TRUE(r.converged) << dim << "D: " << r.diagnosis;
    EXPECT_TRUE(r.verdict.at_equilibrium);
    EXPECT_GT(r.newton_iterations, 0u);
    const PackingMeasures m = measure_packing(s);
    EXPECT_LE(m.unbalanced_force_ratio, std::max(1e-10, r.round_off_floor));
    EXPECT_LE(std::abs(m.pressure - p) / p, 1e-8);
    const double kept = 150.0 - static_cast<double>(m.coordination.rattlers);
    EXPECT_GE(m.coordination.Z_nonrattler, 2.0 * dim - 2.0 * dim / kept) << dim << "D";
  }
}

TEST(EnthalpyPreparation, RelaxedCellCarriesNoShearStress) {
  System s = testing::dilute_gas_system(150, 3, 6, ContactLaw::frictionless(Material{}));
  PreparationSettings ps = fire_settings(s, kPressure);
  ps.cell = CellFreedom::Relaxed;
  const PreparationResult r = prepare_packing(s, ps);
  ASSERT_TRUE(r.converged) << r.diagnosis;
  // Every stress component is at p_t I to the pressure tolerance.
  EXPECT_LE(shear_deviation(measure_packing(s).stress, kPressure, 3), 1e-8);
}

TEST(EnthalpyPreparation, AnElongatedCellKeepsItsShapeUnderTheIsotropicCell) {
  GasSpec spec;
  spec.n = 150;
  spec.dim = 3;
  spec.non_overlapping = true;
  spec.aspect = Vec3(4.0, 1.0, 1.0);
  System s = testing::system_from_gas(spec, 9, ContactLaw::frictionless(Material{}));
  const PreparationResult r = prepare_packing(s, fire_settings(s, kPressure));
  ASSERT_TRUE(r.converged) << r.diagnosis;
  const Mat3& H = s.cell().matrix();
  // Isotropic strains only: the side ratios stay those of the gas, to round-off.
  EXPECT_NEAR(H(0, 0) / H(1, 1), 4.0, 1e-12);
  EXPECT_NEAR(H(2, 2) / H(1, 1), 1.0, 1e-12);
}

TEST(EnthalpyPreparation, UniaxialCellLoadsTheLastAxisOnly) {
  // Fig. 11a's protocol: only the last side strains, until sigma_zz = p_t.
  // The other sides keep the gas's lengths to round-off, and the lateral
  // stresses are whatever the packing carries: below sigma_zz (a packing
  // compressed along z only), not p_t. Frictional, as in the figure.
  ContactLaw law = ContactLaw::from_material(Material{});
  System s = testing::dilute_gas_system(200, 3, 3, law);
  const Mat3 gas = s.cell().matrix();
  PreparationSettings ps = fire_settings(s, kPressure);
  ps.cell = CellFreedom::Uniaxial;
  ps.force_tolerance = 1e-6;  // frictional: FIRE alone, forces and torques
  ps.pressure_tolerance = 1e-4;
  const PreparationResult r = prepare_packing(s, ps);
  ASSERT_TRUE(r.converged) << r.diagnosis;
  ASSERT_NE(r.verdict.find("axial_stress"), nullptr);
  EXPECT_EQ(r.verdict.find("pressure"), nullptr);
  const Mat3& H = s.cell().matrix();
  EXPECT_NEAR(H(0, 0), gas(0, 0), 1e-12 * gas(0, 0));
  EXPECT_NEAR(H(1, 1), gas(1, 1), 1e-12 * gas(1, 1));
  EXPECT_LT(H(2, 2), 0.6 * gas(2, 2)) << "phi 0.3 -> above 0.55 along z alone";
  const PackingMeasures m = measure_packing(s);
  EXPECT_LE(std::abs(m.stress(2, 2) - kPressure) / kPressure, 1e-4);
  EXPECT_LE(m.unbalanced_force_ratio, 1e-6);
  EXPECT_LE(m.torque_ratio, 1e-6);
  EXPECT_LT(0.5 * (m.stress(0, 0) + m.stress(1, 1)), m.stress(2, 2)) << "lateral stresses below the axial one";
}

TEST(EnthalpyPreparation, FrictionalPackingsBalanceForcesAndTorques) {
  System frictionless = testing::dilute_gas_system(150, 3, 7, ContactLaw::frictionless(Material{}));
  ASSERT_TRUE(prepare_packing(frictionless, fire_settings(frictionless, kPressure)).converged);
  const double phi0 = measure_packing(frictionless).packing_fraction;
  double previous_z = 6.5;
  for (double mu : {0.1, 1.0}) {
    ContactLaw law = ContactLaw::from_material(Material{});
    law.friction = mu;
    System s = testing::dilute_gas_system(150, 3, 7, law);
    PreparationSettings ps = fire_settings(s, kPressure);
    ps.force_tolerance = 1e-6;  // frictional: FIRE alone, forces and torques
    ps.pressure_tolerance = 1e-4;
    const PreparationResult r = prepare_packing(s, ps);
    ASSERT_TRUE(r.converged) << "mu_f = " << mu << ": " << r.diagnosis;
    const PackingMeasures m = measure_packing(s);
    EXPECT_LE(m.torque_ratio, 1e-6) << "mu_f = " << mu;
    EXPECT_LE(m.unbalanced_force_ratio, 1e-6) << "mu_f = " << mu;
    EXPECT_GE(m.coordination.Z_nonrattler, 4.0 - 6.0 / 150.0) << "mu_f = " << mu;
    EXPECT_LE(m.coordination.Z_nonrattler, 6.0) << "mu_f = " << mu;
    EXPECT_LT(m.coordination.Z_nonrattler, previous_z) << "Z falls with mu_f";
    EXPECT_LT(m.packing_fraction, phi0) << "mu_f = " << mu;
    previous_z = m.coordination.Z_nonrattler;
  }
}

TEST(EnthalpyPreparation, AStateOfRattlersIsNeverBalanced) {
  // A dilute gas squeezed a little: pairs touch, but no grain keeps D + 1
  // contacts. Relaxation at fixed cell must not call it balanced (its force
  // sum over non-rattlers is empty), whatever the residual.
  System s = testing::gas_system(150, 3, 0.35, 8, ContactLaw::frictionless(Material{}));
  prime_forces(s);
  const PackingMeasures before = measure_packing(s);
  ASSERT_GT(before.coordination.contacts, 0u);
  ASSERT_EQ(before.coordination.rattlers, s.size());
  RelaxSettings rs;
  rs.method = Relaxer::Fire;
  rs.time_step = paper_time_step(0.1, s.particles().min_radius(), Material{});
  rs.max_steps = 20000;
  const RelaxResult r = relax(s, rs);
  EXPECT_TRUE(!r.converged || r.unjammed) << "a state of rattlers was reported balanced";
  const EquilibriumVerdict v = equilibrium_verdict(s, measure_packing(s), std::nullopt, EquilibriumTolerances{});
  EXPECT_FALSE(v.at_equilibrium);
  EXPECT_FALSE(v.has_backbone);
}

}  // namespace
}  // namespace granpack
