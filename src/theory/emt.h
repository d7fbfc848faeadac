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
#pragma once

#include "core/material.h"

namespace granpack::theory {

struct EmtState {
  double pressure = 0.0;  // p >= 0 [Pa] (3D) or [Pa m] (2D)
  double phi = 0.0;       // volume (3D) or area (2D) fraction, in (0, 1)
  double Z = 0.0;         // mean contacts per grain (rattlers excluded), > 0
  double alpha = 1.0;     // tangential stiffness scale, >= 0 (alpha > 1 allowed, as in Fig. 12)
};

struct EmtModuli {
  double bulk = 0.0;    // K [Pa] or [Pa m]
  double shear = 0.0;   // mu [Pa] or [Pa m]
  double strain = 0.0;  // static compressive strain e = -eps >= 0 behind p
};

// 3D EMT at pressure p. Throws InputError for p < 0, phi outside (0, 1),
// Z <= 0, alpha < 0 or a bad material.
EmtModuli emt_3d(const Material& material, const EmtState& state);
// 3D EMT at a given static compressive strain e >= 0 (the strain form used
// by the gap EMT and the sc-EMA); .strain = e.
EmtModuli emt_3d_at_strain(const Material& material, double phi, double Z, double alpha, double strain);
// p(e) = phi Z k_n e^(3/2) / (6 pi) [Pa].
double emt_pressure_3d(const Material& material, double phi, double Z, double strain);

// 2D EMT at pressure p [Pa m] for grains of radius R [m].
EmtModuli emt_2d(const Material& material, const EmtState& state, double radius);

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
