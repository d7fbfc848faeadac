#include "theory/fits.h"

#include <fmt/format.h>
#include <gsl/gsl_fit.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include "core/error.h"
#include "theory/least_squares.h"
#include "theory/validate.h"

namespace granpack::theory {

namespace {

void require_pairs(const std::vector<double>& x, const std::vector<double>& y, const char* xname, const char* yname,
                   std::size_t min_points) {
  if (x.size() != y.size())
    throw InputError(fmt::format("{}: {} values but {}: {} values; need the same count", xname, x.size(), yname,
                                 y.size()));
  if (x.size() < min_points)
    throw InputError(fmt::format("{}: {} points: need at least {}", xname, x.size(), min_points));
  for (std::size_t k = 0; k < x.size(); ++k) {
    require_positive(fmt::format("{}[{}]", xname, k), x[k]);
    require_positive(fmt::format("{}[{}]", yname, k), y[k]);
  }
}

}  // namespace

ScalingFit fit_scaling_exponent(const std::vector<double>& pressure, const std::vector<double>& modulus,
                                double stiffness, double p_min, double p_max) {
  require_pairs(pressure, modulus, "p", "modulus", 1);
  require_positive("k_n", stiffness, "Pa");
  require_positive("p_min", p_min, "Pa");
  if (!(p_max >= p_min)) throw InputError(fmt::format("p_max = {}: must be >= p_min = {} [Pa]", p_max, p_min));
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < pressure.size(); ++k)
    if (pressure[k] >= p_min && pressure[k] <= p_max) {
      lx.push_back(std::log(pressure[k] / stiffness));
      ly.push_back(std::log(modulus[k] / stiffness));
    }
  if (lx.size() < 3)
    throw InputError(fmt::format("pressure window [{}, {}] Pa holds {} points: need at least 3", p_min, p_max,
                                 lx.size()));
  double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
  gsl_fit_linear(lx.data(), 1, ly.data(), 1, lx.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  ScalingFit out;
  out.eta = c1;
  out.sigma_eta = std::sqrt(cov11);
  out.amplitude = std::exp(c0);
  out.sigma_amplitude = out.amplitude * std::sqrt(cov00);
  out.p_min = p_min;
  out.p_max = p_max;
  out.points = lx.size();
  out.chi2 = sumsq;
  return out;
}

std::vector<double> local_log_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  require_pairs(x, y, "x", "y", 3);
  const std::size_t n = x.size();
  std::vector<double> u(n), v(n), out(n);
  for (std::size_t k = 0; k < n; ++k) {
    u[k] = std::log(x[k]);
    v[k] = std::log(y[k]);
    if (k > 0 && !(u[k] > u[k - 1])) throw InputError(fmt::format("x[{}] = {}: x must increase", k, x[k]));
  }
  // Three-point derivative on the stencil (a, b, c), evaluated at u[at].
  auto three_point = [&](std::size_t a, std::size_t at) {
    const double u0 = u[a], u1 = u[a + 1], u2 = u[a + 2], t = u[at];
    const double l0 = ((t - u1) + (t - u2)) / ((u0 - u1) * (u0 - u2));
    const double l1 = ((t - u0) + (t - u2)) / ((u1 - u0) * (u1 - u2));
    const double l2 = ((t - u0) + (t - u1)) / ((u2 - u0) * (u2 - u1));
    return l0 * v[a] + l1 * v[a + 1] + l2 * v[a + 2];
  };
  out[0] = three_point(0, 0);
  for (std::size_t k = 1; k + 1 < n; ++k) out[k] = three_point(k - 1, k);
  out[n - 1] = three_point(n - 3, n - 1);
  return out;
}

OffsetPowerLawFit fit_offset_power_law(const std::vector<double>& pressure, const std::vector<double>& y,
                                       OffsetPowerLaw guess, const std::vector<double>& weight) {
  const bool guessed = guess.scale > 0.0;
  require_pairs(pressure, y, "p", "y", guessed ? 3 : 4);
  if (!weight.empty() && weight.size() != y.size())
    throw InputError(fmt::format("{} weights for {} points: need one per point", weight.size(), y.size()));
  if (!guessed) {
    const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
    guess.offset = *lo - 0.1 * (*hi - *lo);
    std::vector<double> lx, ly;
    for (std::size_t k = 0; k < y.size(); ++k) {
      lx.push_back(std::log(pressure[k]));
      ly.push_back(std::log(y[k] - guess.offset));
    }
    double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
    gsl_fit_linear(lx.data(), 1, ly.data(), 1, lx.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    guess.exponent = c1 > 0.0 ? c1 : 0.5;
    guess.scale = std::exp(-c0 / guess.exponent);
  }
  require_positive("guess.scale", guess.scale);
  require_positive("guess.exponent", guess.exponent);
  const ResidualFunction residual = [&](const std::vector<double>& x, std::vector<double>& r) {
    for (std::size_t k = 0; k < y.size(); ++k)
      r[k] = (weight.empty() ? 1.0 : weight[k]) * (x[0] + std::exp(x[2] * (std::log(pressure[k]) - x[1])) - y[k]);
  };
  const LeastSquaresResult fit =
      least_squares(residual, y.size(), {guess.offset, std::log(guess.scale), guess.exponent});
  OffsetPowerLawFit out;
  out.law = {fit.params[0], std::exp(fit.params[1]), fit.params[2]};
  out.sigma_offset = fit.sigma[0];
  out.sigma_scale = out.law.scale * fit.sigma[1];
  out.sigma_exponent = fit.sigma[2];
  out.chi2 = fit.chi2;
  out.iterations = fit.iterations;
  out.converged = fit.converged;
  return out;
}

namespace {

OffsetPowerLaw three_point_guess(const std::vector<double>& x, const std::vector<double>& y, double exponent) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  OffsetPowerLaw g;
  g.offset = *lo - 0.1 * (*hi - *lo);
  g.exponent = exponent;
  const std::size_t top = static_cast<std::size_t>(hi - y.begin());
  g.scale = x[top] / std::pow(*hi - g.offset, 1.0 / exponent);
  return g;
}

}  // namespace

CurveFit fit_curve(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se,
                   double exponent_guess) {
  CurveFit c;
  c.points = y.size();
  if (x.size() != y.size() || (!se.empty() && se.size() != y.size())) {
    c.note = fmt::format("{} pressures but {} values and {} standard errors", x.size(), y.size(), se.size());
    return c;
  }
  if (c.points < 3) {
    c.note = fmt::format("{} converged pressures: need at least 3 for 3 parameters", c.points);
    return c;
  }
  c.dof = c.points - 3;
  // Weights 1/se. A point without a standard error (one converged seed)
  // gets the largest one of the others; with fewer than 2 standard errors
  // the fit is unweighted.
  std::vector<double> weight(y.size(), 1.0);
  double largest = 0.0;
  std::size_t known = 0, filled = 0;
  for (double s : se)
    if (std::isfinite(s) && s > 0.0) {
      largest = std::max(largest, s);
      ++known;
    }
  c.weighted = known >= 2;
  if (c.weighted)
    for (std::size_t k = 0; k < y.size(); ++k) {
      const bool has = std::isfinite(se[k]) && se[k] > 0.0;
      filled += has ? 0 : 1;
      weight[k] = 1.0 / (has ? se[k] : largest);
    }
  try {
    if (c.points >= 4) {
      c.fit = fit_offset_power_law(x, y);
      if (c.weighted) {
        // GSL's driver ends with "exceeded max number of iterations" when its
        // first iteration finds no step that lowers the cost: from a start
        // that is already a converged fit (equal weights: the same minimum)
        // that is success.
        const bool start_is_minimum = c.fit.converged;
        c.fit = fit_offset_power_law(x, y, start_is_minimum ? c.fit.law : three_point_guess(x, y, exponent_guess), weight);
        c.fit.converged = c.fit.converged || (start_is_minimum && c.fit.iterations <= 1);
      }
    } else {
      c.fit = fit_offset_power_law(x, y, three_point_guess(x, y, exponent_guess), weight);
    }
  } catch (const std::exception& e) {
    c.note = fmt::format("fit failed: {}", e.what());
    return c;
  }
  c.chi2_per_dof = c.dof > 0 ? c.fit.chi2 / static_cast<double>(c.dof) : std::numeric_limits<double>::quiet_NaN();
  const auto& law = c.fit.law;
  c.fitted = c.fit.converged && std::isfinite(law.offset) && std::isfinite(law.scale) && law.exponent > 0.0;
  if (!c.fitted)
    c.note = fmt::format("the least-squares fit did not converge (offset {:.4g}, scale {:.4g}, exponent {:.4g})", law.offset,
                         law.scale, law.exponent);
  else if (c.dof == 0)
    c.note = "3 points for 3 parameters: the curve interpolates them, no uncertainty";
  const auto add_note = [&](const std::string& text) { c.note += (c.note.empty() ? "" : "; ") + text; };
  if (c.fitted && !c.weighted) add_note("unweighted (fewer than 2 pressures with a standard error)");
  if (c.fitted && filled > 0)
    add_note(fmt::format("{} pressure(s) with one converged seed weighted by the largest standard error", filled));
  return c;
}

}  // namespace granpack::theory
