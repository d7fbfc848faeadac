#include "theory/gap_emt.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "core/types.h"
#include "theory/brent.h"
#include "theory/least_squares.h"
#include "theory/validate.h"

namespace granpack::theory {

namespace {

void require_gap(const GapEmt& gap) {
  require_positive("Z_c", gap.Z_c, "contacts per grain at p -> 0");
  require_non_negative("a1R", gap.a1R, "gap density a_1 times R");
  require_open_interval("phi", gap.phi, 0.0, 1.0, "volume fraction");
  require_non_negative("alpha", gap.alpha, "tangential stiffness scale");
}

void require_eps(double eps) { require_negative("eps", eps, "static strain, compression < 0"); }

// Bracket [Z_c e^(1/2) + (2/3) a1R e^(3/2)] shared by K and mu.
double stiffness_bracket(const GapEmt& gap, double e) {
  return gap.Z_c * std::sqrt(e) + (2.0 / 3.0) * gap.a1R * e * std::sqrt(e);
}

EmtCoefficients coefficients(const Material& material, const GapEmt& gap) {
  require_gap(gap);
  return emt_coefficients(material, gap.geometry, gap.phi, gap.alpha);
}

}  // namespace

double gap_pressure(const Material& material, const GapEmt& gap, double eps) {
  require_eps(eps);
  const double e = -eps;
  return coefficients(material, gap).pressure * (gap.Z_c * std::pow(e, 1.5) + 0.4 * gap.a1R * std::pow(e, 2.5));  // Eq. (36)
}

double gap_bulk(const Material& material, const GapEmt& gap, double eps) {
  require_eps(eps);
  return coefficients(material, gap).bulk * stiffness_bracket(gap, -eps);  // Eq. (37)
}

double gap_shear(const Material& material, const GapEmt& gap, double eps) {
  require_eps(eps);
  return coefficients(material, gap).shear * stiffness_bracket(gap, -eps);
}

double gap_coordination(const GapEmt& gap, double eps) {
  require_gap(gap);
  require_eps(eps);
  return gap.Z_c + gap.a1R * (-eps);
}

double gap_strain_at_pressure(const Material& material, const GapEmt& gap, double pressure) {
  const EmtCoefficients c = coefficients(material, gap);
  require_positive("p", pressure, "confining pressure");
  // Solve in u = ln(-eps), where ln p is monotone; the a_1 = 0 (EMT) strain
  // e0 is an upper bound of -eps and the root lies in [1e-6 e0, e0].
  const double e0 = std::pow(pressure / (c.pressure * gap.Z_c), 2.0 / 3.0);
  if (gap.a1R == 0.0) return -e0;
  const double u = brent_root([&](double x) { return std::log(gap_pressure(material, gap, -std::exp(x)) / pressure); },
                              std::log(e0) - std::log(1e6), std::log(e0), 1e-15);
  return -std::exp(u);
}

GapFit fit_gap_a1(const Material& material, const GapEmt& gap, const std::vector<double>& pressure,
                  const std::vector<double>& bulk, double a1R_guess) {
  if (pressure.size() != bulk.size())
    throw InputError(fmt::format("fit_gap_a1: {} pressures but {} moduli", pressure.size(), bulk.size()));
  for (std::size_t k = 0; k < bulk.size(); ++k) {
    require_positive(fmt::format("p[{}]", k), pressure[k], "Pa");
    require_positive(fmt::format("K[{}]", k), bulk[k], "Pa");
  }
  require_non_negative("a1R_guess", a1R_guess);
  const ResidualFunction residual = [&](const std::vector<double>& x, std::vector<double>& r) {
    GapEmt g = gap;
    g.a1R = std::abs(x[0]);  // the model is even in the fitted x, a1R = |x| >= 0
    for (std::size_t k = 0; k < pressure.size(); ++k) {
      const double eps = gap_strain_at_pressure(material, g, pressure[k]);
      r[k] = gap_bulk(material, g, eps) / bulk[k] - 1.0;
    }
  };
  const LeastSquaresResult fit = least_squares(residual, pressure.size(), {a1R_guess});
  return {std::abs(fit.params[0]), fit.sigma[0], fit.chi2, fit.iterations, fit.converged};
}

}  // namespace granpack::theory
