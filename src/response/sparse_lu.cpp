#include "response/sparse_lu.h"

#include <umfpack.h>

#include <stdexcept>

namespace granpack {

SparseLU::~SparseLU() {
  if (numeric_) umfpack_di_free_numeric(&numeric_);
}

SparseLU::Status SparseLU::factorize(const Eigen::SparseMatrix<double>& A) {
  if (A.rows() != A.cols()) throw std::invalid_argument("SparseLU: matrix is not square");
  if (numeric_) umfpack_di_free_numeric(&numeric_);
  A_ = A;
  A_.makeCompressed();
  const int n = static_cast<int>(A_.rows());
  double info[UMFPACK_INFO];
  void* symbolic = nullptr;
  int status = umfpack_di_symbolic(n, n, A_.outerIndexPtr(), A_.innerIndexPtr(), A_.valuePtr(), &symbolic, nullptr, info);
  if (status != UMFPACK_OK) {
    if (symbolic) umfpack_di_free_symbolic(&symbolic);
    return Status::failed;
  }
  status = umfpack_di_numeric(A_.outerIndexPtr(), A_.innerIndexPtr(), A_.valuePtr(), symbolic, &numeric_, nullptr, info);
  umfpack_di_free_symbolic(&symbolic);
  pivot_ratio_ = info[UMFPACK_RCOND];
  factor_nonzeros_ = info[UMFPACK_LNZ] + info[UMFPACK_UNZ];
  if (status == UMFPACK_WARNING_singular_matrix) return Status::singular;
  return status == UMFPACK_OK ? Status::ok : Status::failed;
}

Eigen::MatrixXd SparseLU::solve(const Eigen::MatrixXd& B) const {
  if (!numeric_) throw std::logic_error("SparseLU::solve before a successful factorize");
  Eigen::MatrixXd X(B.rows(), B.cols());
  double info[UMFPACK_INFO];
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    const Eigen::VectorXd b = B.col(c);
    Eigen::VectorXd x(B.rows());
    umfpack_di_solve(UMFPACK_A, A_.outerIndexPtr(), A_.innerIndexPtr(), A_.valuePtr(), x.data(), b.data(), numeric_, nullptr,
                     info);
    X.col(c) = x;
  }
  return X;
}

}  // namespace granpack
