// The table of a sweep over pressures x seeds (x dims, x friction): mean and
// standard error over seeds per (dim, friction, p_target), and the fits of
// the paper per (dim, friction):
//   Z_nonrattler(p) = Z_c + (p/p0)^a      (the paper's Eq. (29); 2D Eq. (E1))
//   phi(p)          = phi_c + (p/p1)^b    (Eq. (30); 2D Eq. (E2))
// Pure functions on vectors of run results: no processes, no files. The
// fits are theory/fits.h's (GSL nonlinear least squares); this file only
// chooses the points, the weights and the starting guess.
// (Layering: protocol uses theory's pure fit functions, which depend on
// core only.)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "theory/fits.h"

namespace granpack {

// What one `granpack prepare` of the sweep ended with (its summary.json).
// The measured values are meaningful when `measured` (a summary was read);
// only converged runs enter the means and the fits.
struct SweepRun {
  std::string name;
  int dim = 3;
  bool frictional = false;
  double p_target = 0.0;       // [Pa] (2D: N/m)
  std::uint64_t seed = 1;
  int exit_code = 0;           // of the prepare process (-signal when killed)
  bool converged = false;
  bool measured = false;
  std::string note;            // why it is excluded, when it is
  double p = 0.0, phi = 0.0, Z = 0.0, Z_nonrattler = 0.0, rattler_fraction = 0.0;
  double unbalanced_force_ratio = 0.0, wall_s = 0.0;
  std::uint64_t steps = 0;
};

// Mean and standard error of the mean, s / sqrt(n) with the sample
// standard deviation s (n - 1 in the denominator). n = 0: both NaN; n = 1:
// the value and NaN (no scatter to estimate it from).
struct MeanSE {
  double mean = 0.0, standard_error = 0.0;
  std::size_t n = 0;
};
MeanSE mean_and_standard_error(const std::vector<double>& values);

struct SweepRow {
  int dim = 3;
  bool frictional = false;
  double p_target = 0.0;
  std::size_t runs = 0, converged = 0;
  MeanSE p, phi, Z, Z_nonrattler, rattler_fraction, unbalanced_force_ratio, wall_s;
};

// One row per (dim, friction, p_target), sorted by dim, friction, p_target;
// the statistics over the converged runs of the group.
std::vector<SweepRow> aggregate_runs(const std::vector<SweepRun>& runs);

// y(p) = offset + (p/scale)^exponent fitted to the rows' means.
struct CurveFit {
  bool fitted = false;     // false: too few points or the fit failed (see note)
  bool weighted = false;   // residuals divided by the standard errors
  std::size_t points = 0;  // pressures with at least one converged run
  std::size_t dof = 0;     // points - 3
  theory::OffsetPowerLawFit fit;  // law and 1-sigma (NaN when dof = 0)
  double chi2_per_dof = 0.0;      // NaN when dof = 0
  std::string note;
};

// Fits y = offset + (x/scale)^exponent, x > 0, with at least 3 points.
// Weighted by 1/se^2 when at least 2 se are finite and > 0 (se may be
// empty: unweighted); a point without one gets the largest of the others.
// Uncertainties as in theory/least_squares.h (covariance scaled by
// chi2/dof, so the scatter about the curve sets them; NaN when dof = 0).
// Start: with 4 or more points the unweighted fit_offset_power_law; with 3,
// offset = min y - range/10 and `exponent_guess`, scale through the top
// point. Never throws for bad data: returns fitted = false with a note.
CurveFit fit_curve(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se,
                   double exponent_guess);

struct SweepFits {
  int dim = 3;
  bool frictional = false;
  CurveFit Z_nonrattler, phi;  // against the mean measured p
};

// Per (dim, friction) with at least `min_points` pressures that converged
// (the fit of a group with fewer says so in its note).
std::vector<SweepFits> fit_sweep(const std::vector<SweepRow>& rows, std::size_t min_points = 3);

}  // namespace granpack
