// EMT with a distribution of gaps (paper Eqs. (35), (36), (37);
// docs/theory.md).
// At zero pressure each grain has Z_c touching neighbours and a density a_1
// of neighbours per unit half-gap h (Eq. (35): P(h) = Z_c delta(h) + a_1 + ...,
// a_2 and higher neglected). Under the static compressive strain eps < 0 a
// neighbour at half-gap h touches with half overlap xi = R(-eps) - h, so
//   p   = phi k_n / (6 pi) [Z_c (-eps)^(3/2) + (2/5)(a_1 R)(-eps)^(5/2)]   (Eq. (36))
//   K   = phi k_n / (12 pi) [Z_c (-eps)^(1/2) + (2/3)(a_1 R)(-eps)^(3/2)]  (Eq. (37))
//   Z   = Z_c + (a_1 R)(-eps)
// and K = dp / d(-3 eps) exactly (the volumetric strain is 3 eps; phi is the
// reference fraction, held fixed, as in the paper). The half-gap convention
// (h = half the surface separation, like xi = half the overlap) is the one
// that reproduces the paper's 2/5 and 2/3; with the full gap they halve.
// Beyond the paper: the shear modulus with the same bracket,
//   mu  = phi (k_n + 3/2 alpha k_t) / (20 pi) [Z_c (-eps)^(1/2) + (2/3)(a_1 R)(-eps)^(3/2)].
// a_1 R (dimensionless) is the parameter the formulas need; a_1 [1/m].
// In 2D the same sums give the same brackets with the 2D EMT coefficients
// (emt.h): p = phi k_n R/(3 pi) [...], K = phi k_n R/(4 pi) [...],
// mu = phi (k_n + alpha k_t) R/(8 pi) [...], K = dp/d(2e) (docs/theory.md).
#pragma once

#include <vector>

#include "core/material.h"
#include "theory/emt.h"

namespace granpack::theory {

struct GapEmt {
  double Z_c = 6.0;   // contacts per grain at p -> 0, > 0
  double a1R = 0.0;   // a_1 R, >= 0 (dimensionless)
  double phi = 0.64;  // volume fraction, in (0, 1)
  double alpha = 1.0; // tangential stiffness scale (shear modulus only)
  EmtGeometry geometry;  // 3D, or 2D with the grain radius
};

// All take the static strain eps < 0 (the paper's sign: compression negative).
// [Pa] in 3D, [Pa m] in 2D.
double gap_pressure(const Material& material, const GapEmt& gap, double eps);
double gap_bulk(const Material& material, const GapEmt& gap, double eps);
double gap_shear(const Material& material, const GapEmt& gap, double eps);
double gap_coordination(const GapEmt& gap, double eps);

// The strain eps < 0 at which gap_pressure = p > 0 (GSL Brent root, to
// relative 1e-15 in ln(-eps)).
double gap_strain_at_pressure(const Material& material, const GapEmt& gap, double pressure);

struct GapFit {
  double a1R = 0.0;        // best a_1 R
  double sigma_a1R = 0.0;  // 1-sigma
  double chi2 = 0.0;       // sum of squared relative residuals (K_model - K)/K
  int iterations = 0;
  bool converged = false;
};

// Least-squares fit of a_1 R to measured bulk moduli K_k at pressures p_k
// (relative residuals, since K spans decades), with gap.Z_c, gap.phi fixed.
GapFit fit_gap_a1(const Material& material, const GapEmt& gap, const std::vector<double>& pressure,
                  const std::vector<double>& bulk, double a1R_guess = 1.0);

}  // namespace granpack::theory
