// Newton polish of a frictionless packing at fixed pressure
// (docs/preparation.md "Default: enthalpy minimisation", step 3): Newton's method on the enthalpy
// H = U + p_t V over the network grains' displacements u and the cell
// strains e the cell may take, with the exact stiffness matrix of the
// contact network (response/stiffness.h; rattlers removed, one grain's
// translation pinned). One iteration solves
//   [ K      -f_E ] [u]   [F]      F: the grain forces,
//   [ -f_E^T  A   ] [e] = [g]      g = V (sigma - p_t I) : E_a, the cell force,
// where f_E are the force fields of the unit strains E_a with the grains
// held (-d2U/du de), and A_ab = d2U/de_a de_b + p_t d2V/de_a de_b with
// d2V/de_a de_b = V (tr E_a tr E_b - tr(E_a E_b)). The Schur complement on
// the cell, A - f_E^T K^-1 f_E, is the relaxed (Wallace) stiffness of the
// cell: positive at a stable packing. K is factorised once per iteration
// (CHOLMOD, Jacobi-scaled), or solved by preconditioned conjugate
// gradients where the factor would not fit (response/shifted_solve.h).
// Far from a minimum the matrix may be
// indefinite: a Levenberg–Marquardt shift (K_s + lambda I, K_s with unit
// diagonal) is then raised by decades until it is solved, and lowered
// again after each full step. A backtracking line search halves the step
// until the enthalpy falls (or, once round-off hides its change, the
// residual |F|^2 + |g / d|^2 over the network). The rattlers
// carry no load: each iteration moves them along their force by F_i / k_i
// (k_i the sum of their normal contact stiffnesses) until their contacts open.
// A matrix that is not positive definite (the state is not yet near a
// stable minimum) ends the polish with `indefinite`, and steps that stop
// converging (see stall_iterations) end it as `stalled`; the caller relaxes
// further with FIRE and tries again.
#pragma once

#include <functional>
#include <limits>
#include <utility>
#include <string>
#include <vector>

#include "dynamics/enthalpy_fire.h"
#include "response/shifted_solve.h"

namespace granpack {

// The polish's loop state at the top of an iteration (a checkpoint
// carries it; "none yet" is the largest double, which JSON keeps).
struct NewtonProgress {
  int iteration = 0;
  double floor = 0.0;     // the round-off floor, estimated at the polish's start
  double lm_shift = 0.0;  // Levenberg–Marquardt shift to start the next factorisation from
  int solves_in_iteration = 0;  // solves the iteration has made already (a safe point between its factorisations)
  double previous_ratio = std::numeric_limits<double>::max();
  // best[k]: the lowest force ratio and stress deviation up to iteration k (for the stall test).
  std::vector<std::pair<double, double>> best;
  // The force ratio of the lowest-ratio state within the round-off floor
  // seen so far (the state itself travels beside: `within_floor`).
  double within_floor_ratio = std::numeric_limits<double>::max();
};

// A safe point: the state to resume from, the progress there, and the
// state within the floor (nullptr: none yet). Offered at the top of every
// iteration, and between the factorisations of one (the state at its top,
// with the next shift to try).
using NewtonCheckpoint = std::function<void(const System& state, const NewtonProgress&, const System* within_floor)>;

struct NewtonSettings {
  double target_pressure = 0.0;  // p_t [Pa] (2D: N/m)
  CellFreedom cell = CellFreedom::Isotropic;
  double force_tolerance = 1e-10;     // on the force ratio (all grains)
  double pressure_tolerance = 1e-8;   // on |sigma - p_t I| / p_t (the components the cell may take)
  // From a force ratio of 1e-6 a stable packing needs a few iterations; far
  // from the minimum LM steps crawl, and FIRE is the faster way back.
  // Newton converges quadratically or not at all: when neither the force
  // ratio nor the stress deviation has fallen tenfold below its best of
  // stall_iterations iterations earlier, the polish stops (`stalled`). A
  // polish whose steps keep making new contacts wanders for many slow
  // iterations, where a FIRE round and a fresh Newton attempt finish sooner
  // (bench/results/2026-12-25-choices-in-the-code.md, "The Newton polish's stall rule").
  // A stall after a state within the round-off floor returns that state, at the floor.
  int stall_iterations = 3;
  ShiftedSolveSettings linear;  // the linear solve: Cholesky or conjugate gradients (cg_tolerance: set per iteration)
  NewtonCheckpoint at_iteration;
  // Continue a checkpointed polish (the system: its live state there).
  const NewtonProgress* resume = nullptr;
  const System* resume_within_floor = nullptr;
};

struct NewtonIteration {
  int iteration = 0;
  double force_ratio = 0.0;       // before the step
  double stress_deviation = 0.0;  // before the step
  double step_fraction = 0.0;     // accepted line-search fraction (0: none)
  double strain = 0.0;            // largest cell strain component applied
  double shift = 0.0;             // Levenberg–Marquardt shift of the unit-diagonal matrix (0: pure Newton)
  int solves = 0;                 // linear solves, the failed ones at smaller shifts included
  LinearSolver solver = LinearSolver::cholesky;  // the linear solve used
  int cg_iterations = 0;          // conjugate-gradient iterations of the solve (0: Cholesky)
  double factor_bytes = 0.0;      // the Cholesky factor's bytes (0: CG)
  std::size_t dofs = 0, rattlers = 0;
  double seconds = 0.0;
};

struct NewtonResult {
  bool converged = false;
  bool indefinite = false;    // the stiffness matrix could not be factorised
  bool at_floor = false;      // stopped at the round-off floor above the tolerance
  bool stalled = false;       // stopped: no tenfold progress in stall_iterations iterations
  double floor = 0.0;         // estimated round-off floor of the force ratio
  double force_ratio = 0.0, stress_deviation = 0.0;
  std::string diagnosis;
  std::vector<NewtonIteration> iterations;
};

// |sigma - p_t I| / p_t over the components the cell may take (isotropic: |p - p_t| / p_t; fixed: 0).
double stress_deviation(const Mat3& stress, double target_pressure, CellFreedom cell, int dim);

// The round-off floor of the force ratio: a position carries an absolute
// error of about eps L (L the cell's longest side), the overlap xi a
// relative one of eps L / xi, the Hertz force 3/2 of that; summed over a
// grain's contacts this is ~10 eps L / <xi>.
double force_ratio_floor(const System& system);

using NewtonObserver = std::function<void(const NewtonIteration&)>;

NewtonResult newton_polish(System& system, const NewtonSettings& settings, const NewtonObserver& observer = {});

// Newton, with FIRE wherever Newton fails (an indefinite matrix or a
// stall): FIRE to a force ratio kTighterFire = 100 times below
// first_fire_tolerance, then 100 times below that, ..., down to the
// round-off floor, where FIRE can get no further either; Newton again after
// each. fire(tolerance, last, progress) runs FIRE on the system after the
// Newton attempt `last` (nullptr: resumed inside this FIRE run, whose
// checkpoints carry `progress`) and returns false when it failed, which
// ends the polish (`fire_failed`).
struct PolishOutcome {
  bool converged = false;
  bool fire_failed = false;
  std::string diagnosis;  // why not (empty when fire_failed: FIRE says why)
  NewtonResult last;      // the last Newton attempt
};

// Where the polish is (a checkpoint carries it).
struct PolishProgress {
  double fire_tolerance = 0.0;  // of the last FIRE run (at first: the hand-over's)
  bool in_fire = false;         // true: a FIRE run to fire_tolerance is under way; false: a Newton attempt
  NewtonProgress newton;        // of the Newton attempt under way
};

using FireFallback = std::function<bool(double force_tolerance, const NewtonResult* last, const PolishProgress& progress)>;
// at_newton_iteration: the Newton attempts' safe points (NewtonCheckpoint).
// resume (with resume_within_floor, nullptr for none): continue a checkpointed polish.
using PolishCheckpoint = std::function<void(const System& state, const PolishProgress&, const System* within_floor)>;
PolishOutcome newton_with_fire_fallback(System& system, const NewtonSettings& settings, double first_fire_tolerance,
                                        const FireFallback& fire, const NewtonObserver& observer = {},
                                        const PolishCheckpoint& at_newton_iteration = {},
                                        const PolishProgress* resume = nullptr, const System* resume_within_floor = nullptr);

}  // namespace granpack
