// Synthetic contact sets for the single-particle theory when no packing is
// at hand (tests, `granpack theory single-particle` without --in): N grains
// of radius R, each with z contacts at the EMT half overlap xi, so that the
// set stands for a packing with Z = z at volume fraction phi (V = N V_0/phi).
// Contacts are not shared between grains: each grain's list is its own
// sample of directions.
#pragma once

#include <cstdint>
#include <vector>

#include "core/material.h"
#include "theory/single_particle.h"

namespace granpack::theory {

enum class ContactDirections {
  Random,  // z independent directions, uniform on the sphere (disordered, unbalanced)
  Spread,  // a Fibonacci set of z points on the sphere, randomly rotated per grain
};

struct SyntheticPacking {
  std::vector<GrainContacts> grains;
  double volume = 0.0;  // N (4/3 pi R^3) / phi [m^3]
  double xi = 0.0;      // half overlap of every contact [m]
};

// Contacts from emt_overlap(p, phi, z, R) with branch 2R n and lever R
// (the EMT's geometry, overlap neglected against R).
SyntheticPacking synthetic_packing(const Material& material, std::size_t n_grains, int z, double radius,
                                   double pressure, double phi, ContactDirections directions, std::uint64_t seed);

}  // namespace granpack::theory
