// Solves (A + shift I) X = B for a symmetric sparse A with unit diagonal
// (a Jacobi-scaled stiffness matrix) at a rising sequence of shifts: the
// linear step of the Newton polish (protocol/newton_polish.h). Two methods:
//   cholesky            CHOLMOD's supernodal sparse Cholesky
//                       (response/sparse_cholesky.h): exact; the symbolic
//                       analysis is done once per matrix and serves every
//                       shift; its factor grows as n^(4/3) in 3D
//   conjugate_gradient  Eigen's conjugate gradients on the Jacobi-scaled
//                       matrix: memory of order nnz(A), converged to a
//                       relative residual `cg_tolerance`; at a tight
//                       residual slower per Newton iteration than Cholesky
//                       where the factor fits, and it does not converge on
//                       a network near isostaticity at N = 10^5. Incomplete
//                       Cholesky needs fewer iterations but was slower
//                       still: its triangular solves are serial
//                       (bench/results/2026-12-25-choices-in-the-code.md,
//                       "Conjugate gradients against Cholesky")
// Either reports a matrix that is not positive definite at this shift as
// no solution: the factorisation breaks down, or CG meets a direction of
// zero or negative curvature, or it does not converge within its
// iteration cap (on an indefinite matrix it need not).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <memory>
#include <optional>

namespace granpack {

// automatic: Cholesky wherever its factor, as CHOLMOD's symbolic analysis
// sizes it, fits the machine: kCholeskyPeakOverFactor times the factor's
// bytes within the available memory (core/memory_estimate.h); else
// conjugate gradients. Where both fit, a whole polish with inexact CG
// (protocol/newton_polish.cpp) is about as fast as with Cholesky, but CG's
// cap makes an indefinite matrix cost it far more than a failed
// factorisation, and near isostaticity CG does not converge at all, so
// Cholesky is the choice where it fits
// (bench/results/2026-12-25-choices-in-the-code.md, "The automatic linear solver").
enum class LinearSolver { automatic, cholesky, conjugate_gradient };
// Peak memory of a polish over its factor's bytes: 1.26 measured on an
// N = 10^5 packing (factor 4.3 GB, peak 5.4 GB with the System and the
// matrices; bench/results/2026-12-25-prepare-n100000-newton.md), with a margin.
inline constexpr double kCholeskyPeakOverFactor = 1.5;

const char* linear_solver_name(LinearSolver solver);  // "automatic", "cholesky", "conjugate_gradient"

struct ShiftedSolveSettings {
  LinearSolver solver = LinearSolver::automatic;
  // CG's relative residual eta: an inexact Newton step lowers the
  // residual by about eta at best (the Newton polish sets it per iteration).
  double cg_tolerance = 1e-8;
  // CG's iteration cap, after which the matrix counts as not positive
  // definite: 0 = 4x the count measured at 3e4 unknowns, scaled with the
  // stiffness's condition number as n^(1/3) in 3D (n^(1/2) in 2D)
  // (bench/results/2026-12-25-choices-in-the-code.md, "Conjugate gradients against Cholesky").
  int cg_max_iterations = 0;
  // automatic: CG also where the factor fits but its factorisation, as
  // analysed, takes more floating-point operations than this (0: no limit).
  double max_factor_flops = 0.0;
};

class SparseCholesky;

// One matrix A, solved at as many shifts as it takes.
class ShiftedSolver {
 public:
  // dim: 2 or 3, for the CG cap. Chooses the method (automatic: analyses A).
  ShiftedSolver(const Eigen::SparseMatrix<double>& A, int dim, const ShiftedSolveSettings& settings);
  ~ShiftedSolver();
  ShiftedSolver(const ShiftedSolver&) = delete;
  ShiftedSolver& operator=(const ShiftedSolver&) = delete;

  // X with (A + shift I) X = B, or none where A + shift I is not positive definite.
  std::optional<Eigen::MatrixXd> solve(double shift, const Eigen::MatrixXd& B);

  LinearSolver solver() const { return solver_; }        // the one used
  // The factorisation (solver() == cholesky): its pivot ratio, its nonzeros,
  // the column where a failed one stopped.
  const SparseCholesky& cholesky() const { return *cholesky_; }
  double factor_flops() const { return factor_flops_; }  // as analysed (automatic and cholesky; 0: CG chosen outright)
  int cg_iterations() const { return cg_iterations_; }   // the most over B's columns in the last solve (0: Cholesky)
  // The last CG solve stopped on a direction of zero or negative curvature
  // (false: it converged, or reached its iteration cap).
  bool cg_curvature_failed() const { return cg_curvature_failed_; }
  double factor_bytes() const { return factor_bytes_; }  // Cholesky: the factor as analysed (0: CG)

 private:
  const Eigen::SparseMatrix<double>& A_;
  int dim_;
  ShiftedSolveSettings settings_;
  LinearSolver solver_;
  std::unique_ptr<SparseCholesky> cholesky_;
  int cg_iterations_ = 0;
  bool cg_curvature_failed_ = false;
  double factor_bytes_ = 0.0, factor_flops_ = 0.0;
};

}  // namespace granpack
