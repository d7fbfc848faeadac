#include "theory/scema.h"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.h"
#include "core/types.h"
#include "theory/brent.h"
#include "theory/validate.h"

namespace granpack::theory {

namespace {

double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// The shear part of the bulk equation's denominator, K_i + h(mu*):
// 4 mu*/3 for spheres (Eq. (39)), mu* for disks.
double bulk_host(double mu, int dim) { return dim == 3 ? 4.0 * mu / 3.0 : mu; }

// Eq. (39) at fixed mu*: the K* in [min K_i, max K_i] where the sum vanishes.
double solve_bulk(const std::vector<double>& c, const std::vector<double>& K, double mu, int dim) {
  const double h = bulk_host(mu, dim);
  return brent_root(
      [&](double k) {
        double s = 0.0;
        for (std::size_t i = 0; i < c.size(); ++i) s += c[i] * (k - K[i]) / (K[i] + h);
        return s;
      },
      min_of(K), max_of(K));
}

// Eq. (41) for spheres; mu K / (K + 2 mu) for disks.
double f_star(double k, double mu, int dim) {
  return dim == 3 ? mu * (9.0 * k + 8.0 * mu) / (6.0 * (k + 2.0 * mu)) : mu * k / (k + 2.0 * mu);
}

struct Path {
  std::vector<double> c, Z;
  EmtCoefficients pre;  // K_i = pre.bulk Z_i e_i^(1/2), mu_i = pre.shear Z_i e_i^(1/2)
  std::vector<double> K, mu;  // scratch
  EffectiveMedium medium(const std::vector<double>& e) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      K[i] = pre.bulk * Z[i] * std::sqrt(e[i]);
      mu[i] = pre.shear * Z[i] * std::sqrt(e[i]);
    }
    return scema_solve(c, K, mu, pre.dim);
  }
};

// y = (ln e_1 .. ln e_n, ln p), t = ln e*.
int path_rhs(double t, const double y[], double dydt[], void* params) {
  auto* path = static_cast<Path*>(params);
  const std::size_t n = path->c.size();
  std::vector<double> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = std::exp(y[i]);
  const EffectiveMedium m = path->medium(e);
  const double e_star = std::exp(t);
  const int dim = path->pre.dim;
  const double h = bulk_host(m.shear, dim);
  for (std::size_t i = 0; i < n; ++i) dydt[i] = e_star / e[i] * (m.bulk + h) / (path->K[i] + h);  // Eq. (44)
  dydt[n] = dim * m.bulk * e_star / std::exp(y[n]);  // dp = D K* de*
  return GSL_SUCCESS;
}

constexpr double kStartRatio = 1e-40;  // e_start / e*: the affine start is forgotten long before e*

}  // namespace

EffectiveMedium scema_solve(const std::vector<double>& fractions, const std::vector<double>& bulk,
                            const std::vector<double>& shear, int dim) {
  if (dim != 2 && dim != 3) throw InputError(fmt::format("dim = {}: must be 2 or 3", dim));
  if (fractions.empty() || fractions.size() != bulk.size() || fractions.size() != shear.size())
    throw InputError(fmt::format("scema_solve: {} fractions, {} bulk and {} shear moduli: need equal, non-zero counts",
                                 fractions.size(), bulk.size(), shear.size()));
  for (std::size_t i = 0; i < fractions.size(); ++i) {
    require_non_negative(fmt::format("c[{}]", i), fractions[i]);
    require_positive(fmt::format("K[{}]", i), bulk[i]);
    require_positive(fmt::format("mu[{}]", i), shear[i]);
  }
  // Eq. (40) with Eq. (39) nested: mu* in [min mu_i, max mu_i] (every term has the
  // sign of mu* - mu_i there, since F* > 0).
  const double mu = brent_root(
      [&](double m) {
        const double k = solve_bulk(fractions, bulk, m, dim);
        const double F = f_star(k, m, dim);
        double s = 0.0;
        for (std::size_t i = 0; i < fractions.size(); ++i) s += fractions[i] * (m - shear[i]) / (shear[i] + F);
        return s;
      },
      min_of(shear), max_of(shear));
  return {solve_bulk(fractions, bulk, mu, dim), mu};
}

ScemaResult scema_at_strain(const Material& material, const ContactNumberDistribution& distribution, double phi,
                            double alpha, double strain, const EmtGeometry& geometry) {
  const EmtCoefficients pre = emt_coefficients(material, geometry, phi, alpha);
  require_positive("strain", strain, "static compressive strain -eps*");
  ScemaResult out;
  out.dim = pre.dim;
  out.distribution = normalised(distribution);
  out.mean_Z = mean_contact_number(out.distribution);
  const std::size_t n = out.distribution.size();
  if (n == 0 || n > 100000)
    throw InputError(fmt::format("contacts-per-grain distribution: {} classes: need 1 to 100000", n));

  Path path;
  for (const auto& cls : out.distribution) {
    path.c.push_back(cls.fraction);
    path.Z.push_back(cls.Z);
  }
  path.pre = pre;
  path.K.resize(n);
  path.mu.resize(n);

  // Affine start at e0: e_i = e0 and p(e0) = (2D/3) K*(e0) e0 (K* ~ e^(1/2) below e0).
  const double e0 = strain * kStartRatio;
  std::vector<double> y(n + 1, std::log(e0));
  const EffectiveMedium m0 = path.medium(std::vector<double>(n, e0));
  y[n] = std::log(2.0 * pre.dim / 3.0 * m0.bulk * e0);

  gsl_odeiv2_system sys{path_rhs, nullptr, n + 1, &path};
  std::unique_ptr<gsl_odeiv2_driver, decltype(&gsl_odeiv2_driver_free)> driver(
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-2, 1e-13, 0.0), gsl_odeiv2_driver_free);
  double t = std::log(e0);
  const int status = gsl_odeiv2_driver_apply(driver.get(), &t, std::log(strain), y.data());
  if (status != GSL_SUCCESS)
    throw PhysicsError(fmt::format("sc-EMA: loading path integration failed ({})", gsl_strerror(status)));
  out.ode_steps = static_cast<int>(driver->n);

  out.strain = strain;
  out.inclusion_strain.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.inclusion_strain[i] = std::exp(y[i]);
  out.pressure = std::exp(y[n]);
  const EffectiveMedium m = path.medium(out.inclusion_strain);
  out.bulk = m.bulk;
  out.shear = m.shear;
  out.emt_same_strain = emt_at_strain(material, geometry, phi, out.mean_Z, alpha, strain);
  out.emt_same_pressure = emt(material, {out.pressure, phi, out.mean_Z, alpha}, geometry);
  return out;
}

ScemaResult scema_at_pressure(const Material& material, const ContactNumberDistribution& distribution,
                              double phi, double alpha, double pressure, const EmtGeometry& geometry) {
  require_positive("p", pressure, "confining pressure");
  // Start from the EMT strain at the mean Z; the path is self-similar,
  // p ~ e*^(3/2), so e* <- e* (p / p(e*))^(2/3) converges in one or two steps.
  double e = emt(material, {pressure, phi, mean_contact_number(normalised(distribution)), alpha}, geometry).strain;
  ScemaResult r;
  for (int it = 0; it < 8; ++it) {
    r = scema_at_strain(material, distribution, phi, alpha, e, geometry);
    if (std::abs(r.pressure / pressure - 1.0) < 1e-12) return r;
    e *= std::pow(pressure / r.pressure, 2.0 / 3.0);
  }
  if (std::abs(r.pressure / pressure - 1.0) < 1e-9) return r;
  throw PhysicsError(fmt::format("sc-EMA: no strain found for p = {} (last p = {})", pressure, r.pressure));
}

}  // namespace granpack::theory
