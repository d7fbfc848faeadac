#include "response/shifted_solve.h"

#include <algorithm>
#include <cmath>
#include <vector>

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

// Conjugate gradients on every column of B at once (one sparse product per
// iteration serves them all), from X = 0, to |r| <= tolerance |b| per
// column; the diagonal preconditioner is the identity, since M has a unit
// diagonal up to the shift. None where a search direction has zero or
// negative curvature (M is not positive definite) or at the iteration cap.
// Eigen's ConjugateGradient, used before, reports neither curvature nor
// runs the columns together.
std::optional<Eigen::MatrixXd> conjugate_gradients(const Eigen::SparseMatrix<double, Eigen::RowMajor>& M,
                                                   const Eigen::MatrixXd& B, double tolerance, int max_iterations,
                                                   int& iterations, bool& curvature_failed) {
  curvature_failed = false;
  const Eigen::Index columns = B.cols();
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(B.rows(), columns), R = B, P = B, MP(B.rows(), columns);
  Eigen::VectorXd rr = R.colwise().squaredNorm().transpose();
  const Eigen::VectorXd target = tolerance * tolerance * B.colwise().squaredNorm().transpose();
  std::vector<bool> done(static_cast<std::size_t>(columns));
  const auto converged = [&] {
    bool all = true;
    for (Eigen::Index c = 0; c < columns; ++c) {
      done[c] = done[c] || rr(c) <= target(c);
      all = all && done[c];
    }
    return all;
  };
  for (iterations = 0; !converged(); ++iterations) {
    if (iterations == max_iterations) return std::nullopt;
    MP.noalias() = M * P;
    for (Eigen::Index c = 0; c < columns; ++c) {
      if (done[c]) continue;
      const double curvature = P.col(c).dot(MP.col(c));
      if (!(curvature > 0.0)) {
        curvature_failed = true;
        return std::nullopt;
      }
      const double step = rr(c) / curvature;
      X.col(c) += step * P.col(c);
      R.col(c) -= step * MP.col(c);
      const double rr_next = R.col(c).squaredNorm();
      P.col(c) = R.col(c) + (rr_next / rr(c)) * P.col(c);
      rr(c) = rr_next;
    }
  }
  return X;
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
  factor_flops_ = cholesky_->factor_flops();
  const bool affordable = settings_.max_factor_flops <= 0.0 || factor_flops_ <= settings_.max_factor_flops;
  if (solver_ == LinearSolver::automatic)
    solver_ = analysed && affordable && kCholeskyPeakOverFactor * factor_bytes_ <= available_memory().bytes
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
  cg_curvature_failed_ = false;
  if (solver_ == LinearSolver::cholesky) {
    if (cholesky_->refactorize(shifted(A_, shift)) != SparseCholesky::Status::ok) return std::nullopt;
    return cholesky_->solve(B);
  }
  // Row-major with both triangles: Eigen runs the products on its OpenMP threads.
  const Eigen::SparseMatrix<double, Eigen::RowMajor> M = shifted(A_, shift);
  const auto n = static_cast<double>(A_.rows());
  const double growth = dim_ == 3 ? std::cbrt(n / 3e4) : std::sqrt(n / 3e4);
  const int cap = settings_.cg_max_iterations > 0 ? settings_.cg_max_iterations
                                                  : static_cast<int>(std::max(1000.0, 4.0 * 5200.0 * growth));
  return conjugate_gradients(M, B, settings_.cg_tolerance, cap, cg_iterations_, cg_curvature_failed_);
}

}  // namespace granpack
