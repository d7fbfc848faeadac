#include "workflow/sweep_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <tuple>

#include "theory/least_squares.h"

namespace granpack {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

using GroupKey = std::tuple<int, bool, double>;  // dim, frictional, p_target

template <class Field>
MeanSE statistic(const std::vector<const SweepRun*>& runs, Field field) {
  std::vector<double> v;
  for (const SweepRun* r : runs) v.push_back(r->*field);
  return mean_and_standard_error(v);
}

// Weighted refinement (or the 3-point fit) from `guess`, in the parameters
// (offset, ln scale, exponent) of theory/fits.cpp so that the scale stays > 0.
// start_is_minimum: the guess is the converged unweighted fit.
theory::OffsetPowerLawFit refine(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& weight, const theory::OffsetPowerLaw& guess,
                                 bool start_is_minimum) {
  const theory::ResidualFunction residual = [&](const std::vector<double>& q, std::vector<double>& r) {
    for (std::size_t k = 0; k < y.size(); ++k)
      r[k] = weight[k] * (q[0] + std::exp(q[2] * (std::log(x[k]) - q[1])) - y[k]);
  };
  const theory::LeastSquaresResult f =
      theory::least_squares(residual, y.size(), {guess.offset, std::log(guess.scale), guess.exponent});
  theory::OffsetPowerLawFit out;
  out.law = {f.params[0], std::exp(f.params[1]), f.params[2]};
  out.sigma_offset = f.sigma[0];
  out.sigma_scale = out.law.scale * f.sigma[1];
  out.sigma_exponent = f.sigma[2];
  out.chi2 = f.chi2;
  out.iterations = f.iterations;
  // GSL's driver ends with "exceeded max number of iterations" when its
  // first iteration finds no step that lowers the cost: from a start that is
  // already a converged fit (equal weights: the same minimum) that is success.
  out.converged = f.converged || (start_is_minimum && f.iterations <= 1);
  return out;
}

theory::OffsetPowerLaw three_point_guess(const std::vector<double>& x, const std::vector<double>& y, double exponent) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  theory::OffsetPowerLaw g;
  g.offset = *lo - 0.1 * (*hi - *lo);
  g.exponent = exponent;
  const std::size_t top = static_cast<std::size_t>(hi - y.begin());
  g.scale = x[top] / std::pow(*hi - g.offset, 1.0 / exponent);
  return g;
}

}  // namespace

MeanSE mean_and_standard_error(const std::vector<double>& values) {
  MeanSE s;
  s.n = values.size();
  if (s.n == 0) return {nan, nan, 0};
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n == 1) {
    s.standard_error = nan;
    return s;
  }
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  const double n = static_cast<double>(s.n);
  s.standard_error = std::sqrt(squares / (n - 1.0) / n);
  return s;
}

std::vector<SweepRow> aggregate_runs(const std::vector<SweepRun>& runs) {
  std::map<GroupKey, std::vector<const SweepRun*>> all, converged;
  for (const SweepRun& r : runs) {
    const GroupKey key{r.dim, r.frictional, r.p_target};
    all[key].push_back(&r);
    if (r.converged && r.measured) converged[key].push_back(&r);
  }
  std::vector<SweepRow> rows;
  for (const auto& [key, members] : all) {
    SweepRow row;
    std::tie(row.dim, row.frictional, row.p_target) = key;
    row.runs = members.size();
    const auto& ok = converged[key];
    row.converged = ok.size();
    row.p = statistic(ok, &SweepRun::p);
    row.phi = statistic(ok, &SweepRun::phi);
    row.Z = statistic(ok, &SweepRun::Z);
    row.Z_nonrattler = statistic(ok, &SweepRun::Z_nonrattler);
    row.rattler_fraction = statistic(ok, &SweepRun::rattler_fraction);
    row.unbalanced_force_ratio = statistic(ok, &SweepRun::unbalanced_force_ratio);
    row.wall_s = statistic(ok, &SweepRun::wall_s);
    rows.push_back(row);
  }
  return rows;
}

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
      c.fit = theory::fit_offset_power_law(x, y);
      if (c.weighted) {
        const bool start_is_minimum = c.fit.converged;
        c.fit = refine(x, y, weight, start_is_minimum ? c.fit.law : three_point_guess(x, y, exponent_guess), start_is_minimum);
      }
    } else {
      c.fit = refine(x, y, weight, three_point_guess(x, y, exponent_guess), false);
    }
  } catch (const std::exception& e) {
    c.note = fmt::format("fit failed: {}", e.what());
    return c;
  }
  c.chi2_per_dof = c.dof > 0 ? c.fit.chi2 / static_cast<double>(c.dof) : nan;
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

std::vector<SweepFits> fit_sweep(const std::vector<SweepRow>& rows, std::size_t min_points) {
  std::map<std::pair<int, bool>, std::vector<const SweepRow*>> groups;
  for (const SweepRow& r : rows) groups[{r.dim, r.frictional}].push_back(&r);
  std::vector<SweepFits> out;
  for (const auto& [key, members] : groups) {
    SweepFits f;
    std::tie(f.dim, f.frictional) = key;
    std::vector<const SweepRow*> ok;
    for (const SweepRow* r : members)
      if (r->converged > 0) ok.push_back(r);
    std::sort(ok.begin(), ok.end(), [](const SweepRow* a, const SweepRow* b) { return a->p.mean < b->p.mean; });
    std::vector<double> p, z, z_se, phi, phi_se;
    for (const SweepRow* r : ok) {
      p.push_back(r->p.mean);
      z.push_back(r->Z_nonrattler.mean);
      z_se.push_back(r->Z_nonrattler.standard_error);
      phi.push_back(r->phi.mean);
      phi_se.push_back(r->phi.standard_error);
    }
    if (ok.size() < min_points) {
      f.Z_nonrattler.points = f.phi.points = ok.size();
      f.Z_nonrattler.note = f.phi.note =
          fmt::format("{} converged pressures: need at least {} for a fit", ok.size(), std::max<std::size_t>(min_points, 3));
    } else {
      // Starting exponents: the paper's (3D 0.30 and 0.62, 2D 0.28 and 0.4).
      f.Z_nonrattler = fit_curve(p, z, z_se, f.dim == 3 ? 0.30 : 0.28);
      f.phi = fit_curve(p, phi, phi_se, f.dim == 3 ? 0.62 : 0.4);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace granpack
