// Self-consistent effective medium approximation (sc-EMA) over the
// distribution of contacts per grain (paper Sec. IV E, Eqs. (39)-(44);
// docs/theory.md "sc-EMA").
//
// The packing is a composite of spherical inclusions; class i (fraction
// c_i, Z_i contacts per grain) has the EMT moduli at its own static
// compressive strain e_i = -eps_i > 0 (Eq. (43), CORRECTED):
//   K_i  = phi k_n / (12 pi) Z_i e_i^(1/2)
//   mu_i = phi (k_n + 3/2 alpha k_t) / (20 pi) Z_i e_i^(1/2)
// The paper prints e_i^(3/2), a misprint: a modulus is dp/deps ~ e^(1/2)
// (compare Eq. (37)); the same holds for its prefactors "16.2, 9.7, 15.8,
// 9.5 GPa", which multiply (-eps*)^(1/2).
// The effective K*, mu* solve (Eqs. (39), (40), (41))
//   sum_i c_i (K* - K_i) / (K_i + 4 mu*/3) = 0,
//   sum_i c_i (mu* - mu_i) / (mu_i + F*) = 0,  F* = mu* (9K* + 8mu*) / (6(K* + 2mu*)),
// and the inclusion strains follow the macroscopic strain e* (Eq. (44))
//   de_i / de* = (K* + 4mu*/3) / (K_i + 4mu*/3),
// integrated along the loading path from zero strain; the pressure follows
// as p = int 3 K* de* (hydrostatic loading, volumetric strain 3 eps*).
//
// 2D (disk-shaped inclusions in a plane; derived in docs/theory.md "sc-EMA in
// 2D"): the classes have the 2D EMT moduli (emt.h), 4 mu*/3 becomes mu*,
//   F* = mu* K* / (K* + 2 mu*),   de_i / de* = (K* + mu*) / (K_i + mu*),
// and p = int 2 K* de* (K the 2D bulk modulus lambda + mu).
//
// Numerics: Eq. (39) is solved for K* at fixed mu* and Eq. (40) for mu*
// with Eq. (39) nested inside, both by GSL's Brent method (each root is bracketed by the
// smallest and largest phase modulus). The path is integrated with GSL's
// rk8pd in tau = ln e* for the states ln e_i and ln p, from e* = 1e-40 x the
// target with the affine start e_i = e*; the start is forgotten like a power
// of e_start / e*, far below the tolerance (the equations are invariant under
// rescaling of all strains, so the path is self-similar: K*, mu* ~ e*^(1/2)).
#pragma once

#include <vector>

#include "core/material.h"
#include "theory/contact_numbers.h"
#include "theory/emt.h"

namespace granpack::theory {

struct EffectiveMedium {
  double bulk = 0.0;   // K*
  double shear = 0.0;  // mu*
};

// Solves Eqs. (39), (40), (41) (dim 3) or their 2D form (dim 2) for phase
// fractions c_i (summing to 1) and phase moduli K_i, mu_i > 0 (any
// consistent unit).
EffectiveMedium scema_solve(const std::vector<double>& fractions, const std::vector<double>& bulk,
                            const std::vector<double>& shear, int dim = 3);

struct ScemaResult {
  int dim = 3;
  double strain = 0.0;    // e* = -eps* > 0
  double pressure = 0.0;  // p = int_0^e* D K* de* [Pa] (2D: [Pa m])
  double bulk = 0.0;      // K* [Pa] (2D: [Pa m])
  double shear = 0.0;     // mu* [Pa] (2D: [Pa m])
  std::vector<double> inclusion_strain;  // e_i, in the order of the (normalised) distribution
  ContactNumberDistribution distribution;  // the normalised input
  double mean_Z = 0.0;                     // sum c_i Z_i
  EmtModuli emt_same_strain;               // EMT at Z = mean_Z and the same e*
  EmtModuli emt_same_pressure;             // EMT at Z = mean_Z and the same p
  int ode_steps = 0;
};

// sc-EMA at the macroscopic static strain e* = -eps* > 0. phi: the volume
// (2D: area) fraction of the grains the distribution counts (on a packing,
// the non-rattlers).
ScemaResult scema_at_strain(const Material& material, const ContactNumberDistribution& distribution, double phi,
                            double alpha, double strain, const EmtGeometry& geometry = {});
// sc-EMA at confining pressure p > 0 [Pa] (2D: [Pa m]): e* is found so that
// the path's p matches to relative 1e-12.
ScemaResult scema_at_pressure(const Material& material, const ContactNumberDistribution& distribution,
                              double phi, double alpha, double pressure, const EmtGeometry& geometry = {});

}  // namespace granpack::theory
