// Solves (A + shift I) X = B for a symmetric sparse A with unit diagonal
// (a Jacobi-scaled stiffness matrix): the linear step of the Newton polish
// (protocol/newton_polish.h). Two methods:
//   cholesky            CHOLMOD's sparse Cholesky (response/sparse_cholesky.h):
//                       exact; its factor grows as n^(4/3) in 3D (about
//                       3.5 GB estimated for 3e5 unknowns, N = 10^5,
//                       core/memory_estimate.h) and its time faster still
//   conjugate_gradient  Eigen's conjugate gradients on the Jacobi-scaled
//                       matrix: memory of order nnz(A), converged to a
//                       relative residual `cg_tolerance`; at a tight
//                       residual slower per Newton iteration than Cholesky
//                       where the factor fits. Incomplete Cholesky needs
//                       fewer iterations but was slower still: its
//                       triangular solves are serial
//                       (bench/results/2026-12-25-choices-in-the-code.md,
//                       "Conjugate gradients against Cholesky")
// Either reports a matrix that is not positive definite at this shift as
// no solution: the factorisation breaks down, or CG does not converge
// within its iteration cap (on an indefinite matrix it need not).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <optional>

namespace granpack {

// automatic: Cholesky while core/memory_estimate.h puts its factor at no
// more than kCholeskyFactorBudget and half the available memory, else
// conjugate gradients. The budget is set by memory: it passes N = 10^5 in
// 3D (3.5 GB estimated) to CG, so that the run stays within 4 GiB; the
// switch comes near N = 65000. Where both fit, a whole polish with inexact
// CG (protocol/newton_polish.cpp) is about as fast as with Cholesky, but
// CG's cap makes an indefinite matrix cost it far more than a failed
// factorisation, so Cholesky stays the choice where it fits
// (bench/results/2026-12-25-choices-in-the-code.md, "The automatic linear solver").
enum class LinearSolver { automatic, cholesky, conjugate_gradient };
inline constexpr double kCholeskyFactorBudget = 2.0 * 1024 * 1024 * 1024;  // bytes

const char* linear_solver_name(LinearSolver solver);  // "automatic", "cholesky", "conjugate_gradient"

// The solver `automatic` stands for on an n x n matrix with nnz nonzeros
// in its upper triangle (the others stand for themselves).
LinearSolver resolve_solver(LinearSolver solver, double n, double nnz_upper, int dim);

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
};

struct ShiftedSolveStats {
  LinearSolver solver = LinearSolver::cholesky;  // the one used
  int cg_iterations = 0;                         // the most over B's columns (0: Cholesky)
};

// dim: 2 or 3, for the automatic choice and the CG cap.
std::optional<Eigen::MatrixXd> solve_shifted(const Eigen::SparseMatrix<double>& A, double shift, const Eigen::MatrixXd& B,
                                             int dim, const ShiftedSolveSettings& settings,
                                             ShiftedSolveStats* stats = nullptr);

}  // namespace granpack
