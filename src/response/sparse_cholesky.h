// Sparse Cholesky factorisation A = L L^T of a symmetric matrix with CHOLMOD
// (SuiteSparse; supernodal, fill-reducing ordering chosen by CHOLMOD):
// factorise once, solve for many right-hand sides. A matrix that is not
// positive definite is reported with the column where the factorisation
// broke down, and its inertia can be counted with an LDL^T factorisation.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <cstddef>
#include <memory>

namespace granpack {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  enum class Status { ok, not_positive_definite, failed };
  // Reads the upper triangle of A (square, compressed): analyze, then refactorize.
  Status factorize(const Eigen::SparseMatrix<double>& A);
  // The symbolic analysis alone (fill-reducing ordering, supernodes): after
  // it, factor_bytes() is what the numeric factor will hold.
  Status analyze(const Eigen::SparseMatrix<double>& A);
  // The numeric factorisation on the last analysis: A must have the
  // pattern analysed (e.g. the analysed matrix plus shift I, where its
  // diagonal is stored).
  Status refactorize(const Eigen::SparseMatrix<double>& A);
  Status status() const { return status_; }
  // Column at which a failed factorisation stopped (n when it succeeded).
  std::size_t failed_column() const { return failed_column_; }
  // CHOLMOD's cheap condition estimate, min(diag L) / max(diag L).
  double pivot_ratio() const { return pivot_ratio_; }
  // Nonzeros of L.
  double factor_nonzeros() const { return factor_nonzeros_; }
  // Bytes of the numeric factor's values and indices, as analysed.
  double factor_bytes() const { return factor_bytes_; }
  // Floating-point operations of the numeric factorisation, as analysed.
  double factor_flops() const { return factor_flops_; }
  // X = A^-1 B (after a successful factorize).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  // Signs of the pivots of an unpivoted simplicial LDL^T factorisation of A
  // (by Sylvester's law, the inertia of A when the factorisation exists).
  // A pivot counts as zero when |D_j| <= zero_tolerance max_j |D_j|.
  struct Inertia {
    bool valid = false;  // false: LDL^T broke down on an exact zero pivot
    long negative = 0, zero = 0, positive = 0;
  };
  static Inertia inertia(const Eigen::SparseMatrix<double>& A, double zero_tolerance);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Status status_ = Status::failed;
  std::size_t failed_column_ = 0;
  double pivot_ratio_ = 0.0;
  double factor_nonzeros_ = 0.0;
  double factor_bytes_ = 0.0;
  double factor_flops_ = 0.0;
};

}  // namespace granpack
