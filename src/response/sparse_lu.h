// Sparse LU factorisation A = P L U Q of a square, non-symmetric matrix with
// UMFPACK (SuiteSparse): factorise once, solve for many right-hand sides.
// For the tangent stiffness of a frictional packing, which its tangential
// forces make non-symmetric (response/tangent_stiffness.h). A singular
// matrix is reported, with UMFPACK's estimate of the reciprocal condition
// number.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace granpack {

class SparseLU {
 public:
  SparseLU() = default;
  ~SparseLU();
  SparseLU(const SparseLU&) = delete;
  SparseLU& operator=(const SparseLU&) = delete;

  enum class Status { ok, singular, failed };
  Status factorize(const Eigen::SparseMatrix<double>& A);
  // min |U_ii| / max |U_ii| (UMFPACK_RCOND): a cheap condition estimate.
  double pivot_ratio() const { return pivot_ratio_; }
  double factor_nonzeros() const { return factor_nonzeros_; }
  // X = A^-1 B (after a successful factorize).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

 private:
  Eigen::SparseMatrix<double> A_;  // compressed, column-major: what UMFPACK reads
  void* numeric_ = nullptr;
  double pivot_ratio_ = 0.0;
  double factor_nonzeros_ = 0.0;
};

}  // namespace granpack
