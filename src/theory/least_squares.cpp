#include "theory/least_squares.h"

#include <fmt/format.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <cmath>
#include <limits>
#include <memory>

#include "core/error.h"

namespace granpack::theory {

namespace {

struct Context {
  const ResidualFunction* residual;
  std::size_t p;
  std::vector<double> params;
  std::vector<double> r;
};

int gsl_residual(const gsl_vector* x, void* data, gsl_vector* f) {
  auto* c = static_cast<Context*>(data);
  for (std::size_t k = 0; k < c->p; ++k) c->params[k] = gsl_vector_get(x, k);
  (*c->residual)(c->params, c->r);
  for (std::size_t i = 0; i < c->r.size(); ++i) {
    if (!std::isfinite(c->r[i])) return GSL_EDOM;
    gsl_vector_set(f, i, c->r[i]);
  }
  return GSL_SUCCESS;
}

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct MatrixDeleter {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};

}  // namespace

LeastSquaresResult least_squares(const ResidualFunction& residual, std::size_t n_residuals,
                                 const std::vector<double>& initial, int max_iterations, double xtol, double gtol) {
  const std::size_t p = initial.size();
  if (p == 0 || n_residuals < p)
    throw InputError(fmt::format("fit: {} data points for {} parameters: need at least as many points as parameters",
                                 n_residuals, p));
  Context ctx{&residual, p, initial, std::vector<double>(n_residuals)};

  gsl_multifit_nlinear_fdf fdf;
  fdf.f = gsl_residual;
  fdf.df = nullptr;  // forward-difference Jacobian
  fdf.fvv = nullptr;
  fdf.n = n_residuals;
  fdf.p = p;
  fdf.params = &ctx;

  gsl_multifit_nlinear_parameters fit_params = gsl_multifit_nlinear_default_parameters();
  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fit_params, n_residuals, p));
  gsl_vector_const_view x0 = gsl_vector_const_view_array(initial.data(), p);

  gsl_error_handler_t* old_handler = gsl_set_error_handler_off();
  int status = gsl_multifit_nlinear_init(&x0.vector, &fdf, w.get());
  int info = 0;
  if (status == GSL_SUCCESS)
    status = gsl_multifit_nlinear_driver(static_cast<std::size_t>(max_iterations), xtol, gtol, 0.0, nullptr, nullptr,
                                         &info, w.get());

  LeastSquaresResult out;
  out.status = gsl_strerror(status);
  out.converged = status == GSL_SUCCESS;
  out.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
  const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
  const gsl_vector* f = gsl_multifit_nlinear_residual(w.get());
  double chi2 = 0.0;
  gsl_blas_ddot(f, f, &chi2);
  out.chi2 = chi2;

  std::unique_ptr<gsl_matrix, MatrixDeleter> cov(gsl_matrix_alloc(p, p));
  const gsl_matrix* J = gsl_multifit_nlinear_jac(w.get());
  const int cov_status = gsl_multifit_nlinear_covar(J, 0.0, cov.get());
  gsl_set_error_handler(old_handler);

  const std::size_t dof = n_residuals - p;
  const double scale = dof > 0 ? chi2 / static_cast<double>(dof) : std::numeric_limits<double>::quiet_NaN();
  out.params.resize(p);
  out.sigma.resize(p);
  out.covariance.assign(p, std::vector<double>(p));
  for (std::size_t a = 0; a < p; ++a) {
    out.params[a] = gsl_vector_get(x, a);
    for (std::size_t b = 0; b < p; ++b)
      out.covariance[a][b] = cov_status == GSL_SUCCESS ? gsl_matrix_get(cov.get(), a, b) * scale
                                                       : std::numeric_limits<double>::quiet_NaN();
    out.sigma[a] = std::sqrt(out.covariance[a][a]);
  }
  return out;
}

}  // namespace granpack::theory
