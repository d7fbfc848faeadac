#include "response/sparse_cholesky.h"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granpack {

namespace {

// A view of the upper triangle of an Eigen matrix as a CHOLMOD matrix (no copy).
cholmod_sparse view_upper(Eigen::SparseMatrix<double>& U) {
  cholmod_sparse A{};
  A.nrow = static_cast<std::size_t>(U.rows());
  A.ncol = static_cast<std::size_t>(U.cols());
  A.nzmax = static_cast<std::size_t>(U.nonZeros());
  A.p = U.outerIndexPtr();
  A.i = U.innerIndexPtr();
  A.nz = nullptr;
  A.x = U.valuePtr();
  A.z = nullptr;
  A.stype = 1;  // symmetric, upper triangle stored
  A.itype = CHOLMOD_INT;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  return A;
}

struct Common {
  cholmod_common c;
  Common() {
    cholmod_start(&c);
    c.print = 0;  // we report, CHOLMOD stays quiet
    c.error_handler = nullptr;
  }
  ~Common() { cholmod_finish(&c); }
  Common(const Common&) = delete;
  Common& operator=(const Common&) = delete;
};

}  // namespace

struct SparseCholesky::Impl {
  Common common;
  cholmod_factor* L = nullptr;
  ~Impl() {
    if (L) cholmod_free_factor(&L, &common.c);
  }
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;

namespace {

Eigen::SparseMatrix<double> upper_triangle(const Eigen::SparseMatrix<double>& A) {
  if (A.rows() != A.cols()) throw std::invalid_argument("SparseCholesky: matrix is not square");
  Eigen::SparseMatrix<double> U = A.triangularView<Eigen::Upper>();
  U.makeCompressed();
  return U;
}

}  // namespace

SparseCholesky::Status SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  cholmod_common* c = &impl_->common.c;
  if (impl_->L) cholmod_free_factor(&impl_->L, c);
  Eigen::SparseMatrix<double> U = upper_triangle(A);
  cholmod_sparse view = view_upper(U);
  // Supernodal is always L L^T, which breaks down on a non-positive pivot
  // (CHOLMOD's simplicial default is L D L^T, which would accept an
  // indefinite matrix).
  c->supernodal = CHOLMOD_SUPERNODAL;
  c->status = CHOLMOD_OK;
  impl_->L = cholmod_analyze(&view, c);
  if (!impl_->L) return status_ = Status::failed;
  // The supernodal factor holds xsize values and ssize row indices.
  factor_bytes_ = static_cast<double>(impl_->L->xsize) * sizeof(double) +
                  static_cast<double>(impl_->L->ssize) * sizeof(int);
  factor_flops_ = c->fl;  // cholmod_analyze's count for the ordering it chose
  return status_ = Status::ok;
}

SparseCholesky::Status SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  return analyze(A) == Status::ok ? refactorize(A) : status_;
}

SparseCholesky::Status SparseCholesky::refactorize(const Eigen::SparseMatrix<double>& A) {
  if (!impl_->L || impl_->L->n != static_cast<std::size_t>(A.rows()))
    throw std::logic_error("SparseCholesky::refactorize without an analysis of a matrix of this size");
  cholmod_common* c = &impl_->common.c;
  Eigen::SparseMatrix<double> U = upper_triangle(A);
  cholmod_sparse view = view_upper(U);
  c->status = CHOLMOD_OK;
  cholmod_factorize(&view, impl_->L, c);
  failed_column_ = impl_->L->minor;
  if (c->status == CHOLMOD_NOT_POSDEF || failed_column_ < impl_->L->n) return status_ = Status::not_positive_definite;
  if (c->status != CHOLMOD_OK) return status_ = Status::failed;
  pivot_ratio_ = cholmod_rcond(impl_->L, c);
  factor_nonzeros_ = c->lnz;
  return status_ = Status::ok;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  if (status_ != Status::ok || impl_->L->xtype == CHOLMOD_PATTERN)
    throw std::logic_error("SparseCholesky::solve without a successful factorisation");
  cholmod_common* c = &impl_->common.c;
  Eigen::MatrixXd rhs = B;
  cholmod_dense b{};
  b.nrow = static_cast<std::size_t>(rhs.rows());
  b.ncol = static_cast<std::size_t>(rhs.cols());
  b.nzmax = b.nrow * b.ncol;
  b.d = b.nrow;
  b.x = rhs.data();
  b.z = nullptr;
  b.xtype = CHOLMOD_REAL;
  b.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, impl_->L, &b, c);
  if (!x) throw std::runtime_error("CHOLMOD solve failed");
  Eigen::MatrixXd out = Eigen::Map<Eigen::MatrixXd>(static_cast<double*>(x->x), rhs.rows(), rhs.cols());
  cholmod_free_dense(&x, c);
  return out;
}

SparseCholesky::Inertia SparseCholesky::inertia(const Eigen::SparseMatrix<double>& A, double zero_tolerance) {
  Common common;
  cholmod_common* c = &common.c;
  c->supernodal = CHOLMOD_SIMPLICIAL;
  c->final_ll = 0;  // keep L D L^T
  Eigen::SparseMatrix<double> U = A.triangularView<Eigen::Upper>();
  U.makeCompressed();
  cholmod_sparse view = view_upper(U);
  Inertia out;
  cholmod_factor* L = cholmod_analyze(&view, c);
  if (!L) return out;
  cholmod_factorize(&view, L, c);
  if (L->minor == L->n && !L->is_ll && !L->is_super) {
    out.valid = true;
    const int* p = static_cast<const int*>(L->p);
    const double* x = static_cast<const double*>(L->x);
    double largest = 0.0;
    for (std::size_t j = 0; j < L->n; ++j) largest = std::max(largest, std::abs(x[p[j]]));
    for (std::size_t j = 0; j < L->n; ++j) {
      const double d = x[p[j]];  // D(j) is stored as the diagonal of column j
      if (std::abs(d) <= zero_tolerance * largest) {
        ++out.zero;
      } else if (d < 0.0) {
        ++out.negative;
      } else {
        ++out.positive;
      }
    }
  }
  cholmod_free_factor(&L, c);
  return out;
}

}  // namespace granpack
