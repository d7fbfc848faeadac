#include "theory/emt.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "core/types.h"
#include "theory/validate.h"

namespace granpack::theory {

namespace {

void require_common(double phi, double Z, double alpha) {
  require_open_interval("phi", phi, 0.0, 1.0, "volume fraction");
  require_positive("Z", Z, "mean contacts per grain");
  require_non_negative("alpha", alpha, "tangential stiffness scale");
}

}  // namespace

void validate(const EmtState& state) {
  require_non_negative("p", state.pressure, "confining pressure");
  require_common(state.phi, state.Z, state.alpha);
}

EmtCoefficients emt_coefficients(const Material& material, const EmtGeometry& geometry, double phi, double alpha) {
  require_material(material);
  require_common(phi, 1.0, alpha);
  const double kn = material.k_n(), kt = material.k_t();
  if (geometry.dim == 3)
    return {3, phi * kn / (6.0 * kPi), phi * kn / (12.0 * kPi), phi * (kn + 1.5 * alpha * kt) / (20.0 * kPi)};
  if (geometry.dim != 2) throw InputError(fmt::format("dim = {}: must be 2 or 3", geometry.dim));
  require_positive("radius", geometry.radius, "grain radius, m");
  const double R = geometry.radius;
  return {2, phi * kn * R / (3.0 * kPi), phi * kn * R / (4.0 * kPi), phi * (kn + alpha * kt) * R / (8.0 * kPi)};
}

double emt_pressure(const Material& material, const EmtGeometry& geometry, double phi, double Z, double strain) {
  require_common(phi, Z, 0.0);
  require_non_negative("strain", strain, "static compressive strain -eps");
  return emt_coefficients(material, geometry, phi, 0.0).pressure * Z * std::pow(strain, 1.5);
}

EmtModuli emt_at_strain(const Material& material, const EmtGeometry& geometry, double phi, double Z, double alpha,
                        double strain) {
  require_common(phi, Z, alpha);
  require_non_negative("strain", strain, "static compressive strain -eps");
  const EmtCoefficients c = emt_coefficients(material, geometry, phi, alpha);
  const double root = std::sqrt(strain);
  return {c.bulk * Z * root, c.shear * Z * root, strain};
}

// 3D: Eqs. (12), (14) with k_t -> alpha k_t (alpha = 0: Eq. (13)).
EmtModuli emt(const Material& material, const EmtState& state, const EmtGeometry& geometry) {
  validate(state);
  const EmtCoefficients c = emt_coefficients(material, geometry, state.phi, state.alpha);
  const double strain = std::pow(state.pressure / (c.pressure * state.Z), 2.0 / 3.0);
  return emt_at_strain(material, geometry, state.phi, state.Z, state.alpha, strain);
}

double emt_k_over_mu_3d(double nu_g, double alpha) {
  require_open_interval("nu_g", nu_g, -1.0, 0.5, "grain Poisson ratio");
  require_non_negative("alpha", alpha, "tangential stiffness scale");
  return 5.0 * (2.0 - nu_g) / (3.0 * ((2.0 - nu_g) + 3.0 * alpha * (1.0 - nu_g)));
}

double emt_poisson_3d(double nu_g) {
  require_open_interval("nu_g", nu_g, -1.0, 0.5, "grain Poisson ratio");
  return nu_g / (2.0 * (5.0 - 3.0 * nu_g));
}

double emt_k_over_mu_2d(double nu_g, double alpha) {
  require_open_interval("nu_g", nu_g, -1.0, 0.5, "grain Poisson ratio");
  require_non_negative("alpha", alpha, "tangential stiffness scale");
  return 2.0 * (2.0 - nu_g) / ((2.0 - nu_g) + 2.0 * alpha * (1.0 - nu_g));
}

double emt_poisson_2d(double nu_g) {
  require_open_interval("nu_g", nu_g, -1.0, 0.5, "grain Poisson ratio");
  return nu_g / (8.0 - 5.0 * nu_g);
}

}  // namespace granpack::theory
