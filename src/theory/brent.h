// One-dimensional root finding on a bracket with GSL's Brent solver, for
// the small scalar equations of the theory module (sc-EMA, gap EMT).
#pragma once

#include <functional>

namespace granpack::theory {

// A root of f in [lo, hi], where f(lo) and f(hi) differ in sign (or one is
// zero), to relative tolerance rel_tol in x. If hi - lo <= rel_tol |hi| the
// bracket itself is the answer and lo is returned without calling f.
// Throws PhysicsError if the bracket does not bracket a root.
double brent_root(const std::function<double(double)>& f, double lo, double hi, double rel_tol = 1e-15);

}  // namespace granpack::theory
