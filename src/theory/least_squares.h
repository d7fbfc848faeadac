// Nonlinear least squares with parameter uncertainties: a thin wrapper of
// GSL's gsl_multifit_nlinear (trust region, Levenberg-Marquardt, Jacobian
// by forward differences) used by the fits of this module (Eqs. (29), (30),
// the a_1 fit of Eq. (37)).
//
// The uncertainties are the usual ones for unknown data errors: covariance
// (J^T J)^-1 scaled by chi^2 / (n - k) at the solution; for n == k they are
// reported as NaN (nothing to estimate the scatter from).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace granpack::theory {

struct LeastSquaresResult {
  std::vector<double> params;
  std::vector<double> sigma;                    // 1-sigma, from the scaled covariance
  std::vector<std::vector<double>> covariance;  // scaled by chi^2/(n - k)
  double chi2 = 0.0;                            // sum of squared residuals at the solution
  int iterations = 0;
  bool converged = false;
  std::string status;  // GSL's word for how it ended
};

// residual(params, r) fills r (size n_residuals) for the given params.
using ResidualFunction = std::function<void(const std::vector<double>& params, std::vector<double>& r)>;

// Minimises sum r_i^2 from `initial`; tolerances are relative (xtol on the
// step, gtol on the gradient). Throws InputError if n_residuals < params.
LeastSquaresResult least_squares(const ResidualFunction& residual, std::size_t n_residuals,
                                 const std::vector<double>& initial, int max_iterations = 200,
                                 double xtol = 1e-12, double gtol = 1e-12);

}  // namespace granpack::theory
