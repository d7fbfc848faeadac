// Corrected EMT (paper Sec. IV D, Eqs. (29), (30), (34);
// docs/theory.md): Eqs. (12) and (14) (or their 2D form, emt.h) evaluated with
// the pressure-dependent coordination and volume fraction
//   Z(p)   = Z_c   + (p / p_0)^a     (Eq. (29);  paper 3D: 6, 10 MPa, 0.30(5))
//   phi(p) = phi_c + (p / p_1)^b     (Eq. (30);  paper 3D: 0.63, 14 GPa, 0.62(6))
// either as measured (fit_offset_power_law in fits.h) or as the paper's.
//
// Since K, mu ~ (phi Z)^(2/3) p^(1/3), the local exponent is
//   d ln K / d ln p = d ln mu / d ln p
//     = 1/3 + (2/3) [a (p/p_0)^a / Z(p) + b (p/p_1)^b / phi(p)],
// which runs from 1/3 at p << p_0 to 1/3 + 2a/3 once (p/p_0)^a >> Z_c (with
// phi ~ const): 5/9 for a = 1/3 (Eq. (34)). The midpoint of that
// crossover, where (p/p_0)^a = Z_c, is at p_x = p_0 Z_c^(1/a); note that for
// the paper's own numbers this is ~4 GPa, not the 10 MPa = p_0 the paper
// names as the crossover pressure (at p_0 the exponent is only ~0.36).
#pragma once

#include "core/material.h"

namespace granpack::theory {

// y(p) = offset + (p / scale)^exponent, p >= 0.
struct OffsetPowerLaw {
  double offset = 0.0;    // y at p = 0 (Z_c or phi_c)
  double scale = 1.0;     // p_0 or p_1 [Pa] (3D) or [Pa m] (2D), > 0
  double exponent = 1.0;  // a or b, > 0

  double operator()(double p) const;
  // d y / d ln p = exponent (p/scale)^exponent.
  double log_derivative(double p) const;
};

// The paper's fits, as published (inputs for comparison, not results).
OffsetPowerLaw paper_Z_of_p_3d();    // Eq. (29): 6 + (p / 10 MPa)^0.30
OffsetPowerLaw paper_phi_of_p_3d();  // Eq. (30): 0.63 + (p / 14 GPa)^0.62
OffsetPowerLaw paper_Z_of_p_2d();    // Eq. (E1): 4 + (p / 18 kPa m)^0.28
OffsetPowerLaw paper_phi_of_p_2d();  // Eq. (E2): 0.835 + (p / 32 MPa m)^0.4

struct CorrectedEmtPoint {
  double pressure = 0.0;    // p [Pa] or [Pa m]
  double Z = 0.0;           // Z(p)
  double phi = 0.0;         // phi(p)
  double bulk = 0.0;        // K [Pa] or [Pa m]
  double shear = 0.0;       // mu
  double log_slope = 0.0;   // d ln K / d ln p = d ln mu / d ln p (analytic)
};

// dim = 3, or dim = 2 with the grain radius [m] (2D EMT of emt.h).
// Throws InputError for p <= 0, phi(p) outside (0, 1), etc.
CorrectedEmtPoint corrected_emt(const Material& material, const OffsetPowerLaw& Z_of_p,
                                const OffsetPowerLaw& phi_of_p, double alpha, double pressure, int dim = 3,
                                double radius = 0.0);

// 1/3 + 2 a / 3: the exponent of K and mu once (p/p_0)^a >> Z_c, phi const.
double corrected_emt_high_pressure_exponent(double z_exponent);
// p_x = p_0 Z_c^(1/a): where the local exponent is midway (phi const).
double corrected_emt_crossover_pressure(const OffsetPowerLaw& Z_of_p);

}  // namespace granpack::theory
