#include "theory/brent.h"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <cmath>
#include <memory>

#include "core/error.h"

namespace granpack::theory {

double brent_root(const std::function<double(double)>& f, double lo, double hi, double rel_tol) {
  if (hi - lo <= rel_tol * std::abs(hi)) return lo;
  const double f_lo = f(lo), f_hi = f(hi);
  if (f_lo == 0.0) return lo;
  if (f_hi == 0.0) return hi;
  if ((f_lo < 0.0) == (f_hi < 0.0))
    throw PhysicsError(fmt::format("brent_root: [{}, {}] does not bracket a root (f = {}, {})", lo, hi, f_lo, f_hi));
  gsl_function g;
  g.function = [](double x, void* data) { return (*static_cast<const std::function<double(double)>*>(data))(x); };
  g.params = const_cast<std::function<double(double)>*>(&f);
  std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> s(gsl_root_fsolver_alloc(gsl_root_fsolver_brent),
                                                                        gsl_root_fsolver_free);
  gsl_root_fsolver_set(s.get(), &g, lo, hi);
  for (int it = 0; it < 300; ++it) {
    gsl_root_fsolver_iterate(s.get());
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s.get()), gsl_root_fsolver_x_upper(s.get()), 0.0, rel_tol) ==
        GSL_SUCCESS)
      break;
  }
  return gsl_root_fsolver_root(s.get());
}

}  // namespace granpack::theory
