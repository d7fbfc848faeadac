#include "theory/emt.h"

#include <cmath>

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

double emt_pressure_3d(const Material& material, double phi, double Z, double strain) {
  require_material(material);
  require_common(phi, Z, 0.0);
  require_non_negative("strain", strain, "static compressive strain -eps");
  return phi * Z * material.k_n() * std::pow(strain, 1.5) / (6.0 * kPi);
}

EmtModuli emt_3d_at_strain(const Material& material, double phi, double Z, double alpha, double strain) {
  require_material(material);
  require_common(phi, Z, alpha);
  require_non_negative("strain", strain, "static compressive strain -eps");
  const double kn = material.k_n(), kt = material.k_t();
  const double s = phi * Z * std::sqrt(strain);
  return {kn * s / (12.0 * kPi), (kn + 1.5 * alpha * kt) * s / (20.0 * kPi), strain};
}

EmtModuli emt_3d(const Material& material, const EmtState& state) {
  require_material(material);
  validate(state);
  const double kn = material.k_n(), kt = material.k_t();
  const double phiZ23 = std::pow(state.phi * state.Z, 2.0 / 3.0);
  const double p13 = std::cbrt(6.0 * kPi * state.pressure / kn);
  EmtModuli m;
  m.bulk = kn / (12.0 * kPi) * phiZ23 * p13;                            // Eq. (12)
  m.shear = (kn + 1.5 * state.alpha * kt) / (20.0 * kPi) * phiZ23 * p13;  // Eq. (14), k_t -> alpha k_t
  m.strain = std::pow(6.0 * kPi * state.pressure / (state.phi * state.Z * kn), 2.0 / 3.0);
  return m;
}

EmtModuli emt_2d(const Material& material, const EmtState& state, double radius) {
  require_material(material);
  validate(state);
  require_positive("radius", radius, "grain radius, m");
  const double knR = material.k_n() * radius, ktR = material.k_t() * radius;
  const double phiZ23 = std::pow(state.phi * state.Z, 2.0 / 3.0);
  const double p13 = std::cbrt(3.0 * kPi * state.pressure / knR);
  EmtModuli m;
  m.bulk = knR / (4.0 * kPi) * phiZ23 * p13;
  m.shear = (knR + state.alpha * ktR) / (8.0 * kPi) * phiZ23 * p13;
  m.strain = std::pow(3.0 * kPi * state.pressure / (state.phi * state.Z * knR), 2.0 / 3.0);
  return m;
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
