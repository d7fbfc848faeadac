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

#include <string>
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

// Fits y = offset + (p/scale)^exponent to (p_k, y_k), p_k, y_k > 0, by
// least squares on the residuals weight_k (offset + (p_k/scale)^exponent
// - y_k) (weight empty: 1), in the parameters (offset, ln scale, exponent)
// so that the scale stays > 0. From `guess` (at least 3 points), or without
// one (guess.scale <= 0; at least 4 points) from offset = min y minus a
// tenth of the range and a straight line through ln(y - offset) vs ln p.
OffsetPowerLawFit fit_offset_power_law(const std::vector<double>& pressure, const std::vector<double>& y,
                                       OffsetPowerLaw guess = {0.0, 0.0, 0.0}, const std::vector<double>& weight = {});

// The fit of a measured curve y(x) = offset + (x/scale)^exponent (Eqs. (29),
// (30): Z(p), phi(p) over the seeds' means), with what a table says of it.
struct CurveFit {
  bool fitted = false;     // false: too few points or the fit failed (see note)
  bool weighted = false;   // residuals divided by the standard errors
  std::size_t points = 0;  // pressures with at least one converged run
  std::size_t dof = 0;     // points - 3
  OffsetPowerLawFit fit;   // law and 1-sigma (NaN when dof = 0)
  double chi2_per_dof = 0.0;  // NaN when dof = 0
  std::string note;
};

// Fits y = offset + (x/scale)^exponent, x > 0, with at least 3 points.
// Weighted by 1/se^2 when at least 2 se are finite and > 0 (se may be
// empty: unweighted); a point without one gets the largest of the others.
// Uncertainties as in least_squares.h (covariance scaled by chi2/dof, so the
// scatter about the curve sets them; NaN when dof = 0). Start: with 4 or
// more points the unweighted fit; with 3, offset = min y - range/10 and
// `exponent_guess`, scale through the top point. Never throws for bad data:
// returns fitted = false with a note.
CurveFit fit_curve(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se,
                   double exponent_guess);

}  // namespace granpack::theory
