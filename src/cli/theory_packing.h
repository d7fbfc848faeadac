// What the theories take from a packing (`granpack theory ... --in
// packing.h5`): the material, p, phi and Z without rattlers (EMT), the
// contacts per non-rattler grain (sc-EMA), and every non-rattler grain's
// contacts with their Hertz–Mindlin stiffnesses (single-particle theory,
// Eqs. (53)-(60)).
#pragma once

#include <string>
#include <vector>

#include "core/material.h"
#include "theory/single_particle.h"

namespace granpack::cli {

struct PackingForTheory {
  Material material;
  int dim = 3;
  double pressure = 0.0, phi = 0.0, Z_nonrattler = 0.0, volume = 0.0;
  std::vector<int> contacts_per_grain;         // non-rattlers only
  std::vector<theory::GrainContacts> grains;   // non-rattlers only
};

PackingForTheory packing_for_theory(const std::string& path);

}  // namespace granpack::cli
