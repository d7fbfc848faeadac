// Elastic energy stored in one contact, for energy-conservation checks.
// Normal: U_n = int F_n d(2 xi) = (8/15) k_n R^(1/2) xi^(5/2) for Hertz
// (Eq. (3) with the full overlap 2 xi as the conjugate displacement), and
// 2 c xi^(b+1) / (b + 1) for the power law. Tangential: the spring energy
// |F_t|^2 / (2 k_rel) with k_rel = alpha k_t (R xi)^(1/2) / 2 the stiffness
// on the relative displacement 2s; exact while xi is constant (the Mindlin
// spring has no potential when xi changes, see docs/conventions.md).
#pragma once

#include <cmath>

#include "contact/pair_kernel.h"

namespace granpack {

inline double normal_energy(const ContactLaw& law, double Ri, double Rj, double xi) {
  if (!(xi > 0.0)) return 0.0;
  if (law.normal.kind == NormalLaw::Kind::Hertz)
    return (8.0 / 15.0) * law.k_n * std::sqrt(reduced_radius(Ri, Rj)) * std::pow(xi, 2.5);
  const double b = law.normal.exponent;
  return 2.0 * law.normal.coefficient * std::pow(xi, b + 1.0) / (b + 1.0);
}

inline double tangential_energy(const ContactLaw& law, double Ri, double Rj, double xi, const Vec3& ft) {
  if (!law.has_tangential() || !(xi > 0.0)) return 0.0;
  const double k_rel = mindlin_stiffness(law.alpha * law.k_t, std::sqrt(reduced_radius(Ri, Rj) * xi));
  return ft.squaredNorm() / (2.0 * k_rel);
}

}  // namespace granpack
