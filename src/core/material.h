// Grain material (docs/physics.md "Grains"). Default: glass,
// mu_g = 29 GPa, nu_g = 0.2,
// rho_g = 2600 kg/m^3. The paper's contact stiffnesses are derived here:
//   k_n = 4 mu_g / (1 - nu_g)   (Eq. (3))
//   k_t = 8 mu_g / (2 - nu_g)   (Eq. (4))
#pragma once

namespace granpack {

struct Material {
  double shear_modulus = 29e9;  // mu_g [Pa]
  double poisson = 0.2;         // nu_g [-], in (-1, 0.5)
  double density = 2600.0;      // rho_g [kg/m^3]

  double k_n() const { return 4.0 * shear_modulus / (1.0 - poisson); }
  double k_t() const { return 8.0 * shear_modulus / (2.0 - poisson); }
  // Young's modulus E = 2 mu (1 + nu), used to talk to LAMMPS.
  double youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson); }

  // Throws InputError naming the offending field.
  void validate() const;
};

}  // namespace granpack
