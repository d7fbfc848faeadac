// The table of a sweep over pressures x seeds (x dims, x friction): mean and
// standard error over seeds per (dim, friction, p_target), and the fits of
// the paper per (dim, friction):
//   Z_nonrattler(p) = Z_c + (p/p0)^a      (the paper's Eq. (29); 2D Eq. (E1))
//   phi(p)          = phi_c + (p/p1)^b    (Eq. (30); 2D Eq. (E2))
// Pure functions on vectors of run results: no processes, no files. The
// statistics and the fits are theory's (statistics.h; fits.h fit_curve,
// weighted by the seeds' standard errors); this file groups the runs and
// picks the points and the starting exponents.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "theory/fits.h"
#include "theory/statistics.h"

namespace granpack {

using theory::CurveFit;
using theory::MeanSE;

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

struct SweepFits {
  int dim = 3;
  bool frictional = false;
  CurveFit Z_nonrattler, phi;  // against the mean measured p
};

// Per (dim, friction) with at least `min_points` pressures that converged
// (the fit of a group with fewer says so in its note).
std::vector<SweepFits> fit_sweep(const std::vector<SweepRow>& rows, std::size_t min_points = 3);

}  // namespace granpack
