// What the theories (src/theory) take from a packing (`granpack theory ...
// --in packing.h5`): the material, the dimension, p, the density of load-bearing
// contacts phi_nr Z_nr (EMT; docs/theory.md "Contact density"), the contacts
// per non-rattler grain (sc-EMA), and every non-rattler grain's contacts
// with their Hertz–Mindlin stiffnesses (single-particle theory, Eqs. (53)-(60)).
#pragma once

#include <vector>

#include "core/material.h"
#include "dynamics/system.h"
#include "theory/single_particle.h"

namespace granpack {

struct TheoryInputs {
  Material material;
  int dim = 3;
  double pressure = 0.0;
  double phi = 0.0;             // all grains: the mass density phi rho_g of the sound speeds
  double phi_nonrattler = 0.0;  // the non-rattlers' solid fraction: with Z_nr, the contact density
  double Z_nonrattler = 0.0;
  double volume = 0.0;          // the cell's volume (2D: area)
  // sqrt(<R^2>) over the non-rattlers: the R of the 2D EMT, for which
  // phi_nr Z_nr / (2 pi R^2) is the packing's contacts per area.
  double radius = 0.0;
  std::vector<int> contacts_per_grain;         // non-rattlers only
  std::vector<theory::GrainContacts> grains;   // non-rattlers only
};

// Throws InputError when every grain is a rattler (no contact network).
TheoryInputs theory_inputs(const System& system, const Material& material);

}  // namespace granpack
