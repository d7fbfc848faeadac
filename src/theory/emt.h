// Effective medium theory (EMT) of a Hertz-Mindlin packing under isotropic
// confinement: affine strain, isotropic contact directions, every grain the
// same (paper Sec. II B; docs/theory.md).
//
// 3D, Eqs. (12), (14) with k_t -> alpha k_t (Eq. (13) is alpha = 0):
//   K_e  = k_n / (12 pi) (phi Z)^(2/3) (6 pi p / k_n)^(1/3)
//   mu_e = (k_n + 3/2 alpha k_t) / (20 pi) (phi Z)^(2/3) (6 pi p / k_n)^(1/3)
// with k_n = 4 mu_g/(1-nu_g), k_t = 8 mu_g/(2-nu_g) [Pa]; p, K, mu in Pa.
// The static compressive strain e = -eps > 0 behind p (each contact has
// half overlap xi = R e) is  p = phi Z k_n e^(3/2) / (6 pi)  (Eq. (36) with
// a_1 = 0), so K_e = phi Z k_n e^(1/2)/(12 pi) and mu_e likewise.
//
// 2D (Appendix E: 3D Hertz-Mindlin spheres of radius R whose centres lie in
// a plane, uniform in-plane contact directions; derived in docs/theory.md):
//   p    = phi Z k_n R e^(3/2) / (3 pi)                         [Pa m]
//   K_e  = k_n R / (4 pi) (phi Z)^(2/3) (3 pi p / (k_n R))^(1/3) [Pa m]
//   mu_e = (k_n + alpha k_t) R / (8 pi) (phi Z)^(2/3) (3 pi p / (k_n R))^(1/3)
// with phi the area fraction of the cross sections and K = lambda + mu the
// 2D bulk modulus. Not in the paper, which gives only the 2D simulations.
//
// Both neglect terms of relative order p/K ~ e (the change of the branch
// vectors and of the volume under the strain increment).
//
// In D dimensions every EMT-type theory (this one, the gap EMT, the sc-EMA)
// is built from three per-contact coefficients (EmtCoefficients):
//   p = P Z e^(3/2),  K = B Z e^(1/2),  mu = S Z e^(1/2),  K = dp/d(D e).
// phi Z is the density of load-bearing contacts: on a packing, phi and Z
// are both those of the non-rattler grains (docs/theory.md "Contact density").
#pragma once

#include "core/material.h"

namespace granpack::theory {

struct EmtState {
  double pressure = 0.0;  // p >= 0 [Pa] (3D) or [Pa m] (2D)
  double phi = 0.0;       // volume (3D) or area (2D) fraction, in (0, 1)
  double Z = 0.0;         // mean contacts per grain (rattlers excluded), > 0
  double alpha = 1.0;     // tangential stiffness scale, >= 0 (alpha > 1 allowed, as in Fig. 12)
};

// The dimension and, in 2D, the grain radius: the 2D moduli scale with k_n R.
struct EmtGeometry {
  int dim = 3;          // 2 or 3
  double radius = 0.0;  // grain radius R [m]; 2D only (> 0 there)
};

struct EmtCoefficients {
  int dim = 3;
  double pressure = 0.0;  // P: 3D phi k_n/(6 pi) [Pa];        2D phi k_n R/(3 pi) [Pa m]
  double bulk = 0.0;      // B: 3D phi k_n/(12 pi);            2D phi k_n R/(4 pi)
  double shear = 0.0;     // S: 3D phi (k_n + 3/2 alpha k_t)/(20 pi); 2D phi (k_n + alpha k_t) R/(8 pi)
};

// Throws InputError for a bad material, dim, phi, alpha or (2D) radius.
EmtCoefficients emt_coefficients(const Material& material, const EmtGeometry& geometry, double phi, double alpha);

struct EmtModuli {
  double bulk = 0.0;    // K [Pa] or [Pa m]
  double shear = 0.0;   // mu [Pa] or [Pa m]
  double strain = 0.0;  // static compressive strain e = -eps >= 0 behind p
};

// EMT at pressure p. Throws InputError for p < 0, phi outside (0, 1),
// Z <= 0, alpha < 0, a bad material or a bad geometry.
EmtModuli emt(const Material& material, const EmtState& state, const EmtGeometry& geometry);
inline EmtModuli emt_3d(const Material& material, const EmtState& state) { return emt(material, state, {3, 0.0}); }
// 2D EMT at pressure p [Pa m] for grains of radius R [m].
inline EmtModuli emt_2d(const Material& material, const EmtState& state, double radius) {
  return emt(material, state, {2, radius});
}
// EMT at a given static compressive strain e >= 0 (the strain form used by
// the gap EMT and the sc-EMA); .strain = e.
EmtModuli emt_at_strain(const Material& material, const EmtGeometry& geometry, double phi, double Z, double alpha,
                        double strain);
// p(e) = P Z e^(3/2): 3D phi Z k_n e^(3/2)/(6 pi) [Pa], 2D phi Z k_n R e^(3/2)/(3 pi) [Pa m].
double emt_pressure(const Material& material, const EmtGeometry& geometry, double phi, double Z, double strain);

// Closed forms. 3D: K_e/mu_e = 5 k_n / (3 (k_n + 3/2 alpha k_t))
//                            = 5 (2 - nu_g) / (3 ((2 - nu_g) + 3 alpha (1 - nu_g))),
// which is Eq. (17), 5(2 - nu_g)/(3(5 - 4 nu_g)), at alpha = 1.
double emt_k_over_mu_3d(double nu_g, double alpha = 1.0);
// Eq. (18) (alpha = 1): nu_e = nu_g / (2 (5 - 3 nu_g)), from the standard
// relation poisson_ratio_3d (the printed general formula is misprinted).
double emt_poisson_3d(double nu_g);
// 2D: K_e/mu_e = 2 k_n/(k_n + alpha k_t) = 2 (2 - nu_g)/((2 - nu_g) + 2 alpha (1 - nu_g));
// at alpha = 1: 2(2 - nu_g)/(4 - 3 nu_g), nu_2D = nu_g / (8 - 5 nu_g).
double emt_k_over_mu_2d(double nu_g, double alpha = 1.0);
double emt_poisson_2d(double nu_g);

// Validates an EmtState (names: p, phi, Z, alpha).
void validate(const EmtState& state);

}  // namespace granpack::theory
