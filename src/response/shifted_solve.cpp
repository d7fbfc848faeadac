#include "response/shifted_solve.h"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cmath>

#include "core/memory_estimate.h"
#include "response/sparse_cholesky.h"

namespace granpack {

namespace {

Eigen::SparseMatrix<double> shifted(const Eigen::SparseMatrix<double>& A, double shift) {
  Eigen::SparseMatrix<double> out = A;
  if (shift > 0.0) {
    Eigen::SparseMatrix<double> identity(A.rows(), A.cols());
    identity.setIdentity();
    out += shift * identity;
  }
  return out;
}

}  // namespace

const char* linear_solver_name(LinearSolver solver) {
  switch (solver) {
    case LinearSolver::automatic: return "automatic";
    case LinearSolver::cholesky: return "cholesky";
    case LinearSolver::conjugate_gradient: return "conjugate_gradient";
  }
  return "";
}

ShiftedSolver::ShiftedSolver(const Eigen::SparseMatrix<double>& A, int dim, const ShiftedSolveSettings& settings)
    : A_(A), dim_(dim), settings_(settings), solver_(settings.solver) {
  if (solver_ == LinearSolver::conjugate_gradient) return;
  cholesky_ = std::make_unique<SparseCholesky>();
  // A has a unit diagonal, so A + shift I has A's pattern: one analysis serves every shift.
  const bool analysed = cholesky_->analyze(A) == SparseCholesky::Status::ok;
  factor_bytes_ = cholesky_->factor_bytes();
  if (solver_ == LinearSolver::automatic)
    solver_ = analysed && kCholeskyPeakOverFactor * factor_bytes_ <= available_memory().bytes
                  ? LinearSolver::cholesky
                  : LinearSolver::conjugate_gradient;
  if (solver_ == LinearSolver::conjugate_gradient) {
    cholesky_.reset();
    factor_bytes_ = 0.0;
  }
}

ShiftedSolver::~ShiftedSolver() = default;

std::optional<Eigen::MatrixXd> ShiftedSolver::solve(double shift, const Eigen::MatrixXd& B) {
  cg_iterations_ = 0;
  if (solver_ == LinearSolver::cholesky) {
    if (cholesky_->refactorize(shifted(A_, shift)) != SparseCholesky::Status::ok) return std::nullopt;
    return cholesky_->solve(B);
  }
  // Row-major with both triangles: Eigen runs the products on its OpenMP
  // threads. The diagonal preconditioner is the Jacobi scaling again (A has
  // unit diagonal, up to the shift).
  const Eigen::SparseMatrix<double, Eigen::RowMajor> M = shifted(A_, shift);
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double, Eigen::RowMajor>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(settings_.cg_tolerance);
  const auto n = static_cast<double>(A_.rows());
  const double growth = dim_ == 3 ? std::cbrt(n / 3e4) : std::sqrt(n / 3e4);
  cg.setMaxIterations(settings_.cg_max_iterations > 0 ? settings_.cg_max_iterations
                                                      : static_cast<int>(std::max(1000.0, 4.0 * 5200.0 * growth)));
  cg.compute(M);
  Eigen::MatrixXd X(B.rows(), B.cols());
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    X.col(c) = cg.solve(B.col(c));
    if (cg.info() != Eigen::Success) return std::nullopt;
    cg_iterations_ = std::max(cg_iterations_, static_cast<int>(cg.iterations()));
  }
  return X;
}

}  // namespace granpack
