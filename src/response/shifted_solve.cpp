#include "response/shifted_solve.h"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cmath>

#include "core/memory_estimate.h"
#include "response/sparse_cholesky.h"

namespace granpack {

const char* linear_solver_name(LinearSolver solver) {
  switch (solver) {
    case LinearSolver::automatic: return "automatic";
    case LinearSolver::cholesky: return "cholesky";
    case LinearSolver::conjugate_gradient: return "conjugate_gradient";
  }
  return "";
}

LinearSolver resolve_solver(LinearSolver solver, double n, double nnz_upper, int dim) {
  if (solver != LinearSolver::automatic) return solver;
  const double factor = factor_memory(n, nnz_upper, dim).bytes;
  return factor <= std::min(kCholeskyFactorBudget, 0.5 * available_memory().bytes) ? LinearSolver::cholesky
                                                                                   : LinearSolver::conjugate_gradient;
}

std::optional<Eigen::MatrixXd> solve_shifted(const Eigen::SparseMatrix<double>& A, double shift, const Eigen::MatrixXd& B,
                                             int dim, const ShiftedSolveSettings& s, ShiftedSolveStats* stats) {
  const auto n = static_cast<double>(A.rows());
  const LinearSolver solver = resolve_solver(s.solver, n, 0.5 * static_cast<double>(A.nonZeros() + A.rows()), dim);
  Eigen::SparseMatrix<double> shifted = A;
  if (shift > 0.0) {
    Eigen::SparseMatrix<double> identity(A.rows(), A.cols());
    identity.setIdentity();
    shifted += shift * identity;
  }
  if (stats) *stats = {solver, 0};
  if (solver == LinearSolver::cholesky) {
    SparseCholesky chol;
    if (chol.factorize(shifted) != SparseCholesky::Status::ok) return std::nullopt;
    return chol.solve(B);
  }
  // Row-major with both triangles: Eigen runs the products on its OpenMP
  // threads. The diagonal preconditioner is the Jacobi scaling again (A has
  // unit diagonal, up to the shift).
  const Eigen::SparseMatrix<double, Eigen::RowMajor> M = shifted;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double, Eigen::RowMajor>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(s.cg_tolerance);
  const double growth = dim == 3 ? std::cbrt(n / 3e4) : std::sqrt(n / 3e4);
  cg.setMaxIterations(s.cg_max_iterations > 0 ? s.cg_max_iterations
                                              : static_cast<int>(std::max(1000.0, 4.0 * 5200.0 * growth)));
  cg.compute(M);
  Eigen::MatrixXd X(B.rows(), B.cols());
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    X.col(c) = cg.solve(B.col(c));
    if (cg.info() != Eigen::Success) return std::nullopt;
    if (stats) stats->cg_iterations = std::max(stats->cg_iterations, static_cast<int>(cg.iterations()));
  }
  return X;
}

}  // namespace granpack
