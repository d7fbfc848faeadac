// Fits of measured curves (Eqs. (29), (30), (49); docs/theory.md
// "Fits"):
//  - the scaling exponent eta of mu ~ k_n A (p / k_n)^eta (or of K) over a
//    pressure window: a straight line ln(mu/k_n) = ln A + eta ln(p/k_n)
//    (GSL gsl_fit_linear), with 1-sigma errors from the scatter;
//  - local slopes d ln y / d ln x (second-order three-point differences on
//    an uneven grid, one-sided at the ends);
//  - y(p) = offset + (p / scale)^exponent (Eqs. (29) and (30)) by nonlinear
//    least squares (least_squares.h), with the parameter uncertainties.
#pragma once

#include <vector>

#include "theory/corrected_emt.h"

namespace granpack::theory {

struct ScalingFit {
  double eta = 0.0, sigma_eta = 0.0;              // exponent and its 1-sigma
  double amplitude = 0.0, sigma_amplitude = 0.0;  // A and its 1-sigma (propagated from ln A)
  double p_min = 0.0, p_max = 0.0;                // the window used [Pa]
  std::size_t points = 0;                         // points inside the window
  double chi2 = 0.0;                              // sum of squared residuals in ln
};

// Fit over the points with p_min <= p <= p_max (all p, y > 0; at least 3
// points in the window, else InputError). stiffness = k_n [Pa].
ScalingFit fit_scaling_exponent(const std::vector<double>& pressure, const std::vector<double>& modulus,
                                double stiffness, double p_min, double p_max);

// d ln y / d ln x at every point (x increasing, x, y > 0, at least 3 points).
std::vector<double> local_log_slopes(const std::vector<double>& x, const std::vector<double>& y);

struct OffsetPowerLawFit {
  OffsetPowerLaw law;
  double sigma_offset = 0.0, sigma_scale = 0.0, sigma_exponent = 0.0;  // 1-sigma
  double chi2 = 0.0;
  int iterations = 0;
  bool converged = false;
};

// Fits y = offset + (p/scale)^exponent to (p_k, y_k), p_k > 0 (at least 4
// points). The guess, if not given (scale <= 0), is offset = min y minus a
// tenth of the range and a straight line through ln(y - offset) vs ln p.
OffsetPowerLawFit fit_offset_power_law(const std::vector<double>& pressure, const std::vector<double>& y,
                                       OffsetPowerLaw guess = {0.0, 0.0, 0.0});

}  // namespace granpack::theory
