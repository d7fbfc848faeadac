// Synthetic contact sets for the single-particle theory when no packing is
// at hand (tests, `granpack theory single-particle` without --in): N grains
// of radius R, each with z contacts at the EMT half overlap xi = R e, so that
// the set stands for a packing with Z = z at volume fraction phi
// (V = N V_0/phi). In 2D the directions lie in the plane, V is the area
// N pi R^2/phi and e is the 2D EMT strain (emt.h).
// Contacts are not shared between grains: each grain's list is its own
// sample of directions.
#pragma once

#include <cstdint>
#include <vector>

#include "core/material.h"
#include "theory/single_particle.h"

namespace granpack::theory {

enum class ContactDirections {
  Random,  // z independent directions, uniform on the sphere (2D: circle) (disordered, unbalanced)
  Spread,  // 3D: a Fibonacci set of z points on the sphere, randomly rotated per grain;
           // 2D: z equally spaced angles, randomly rotated per grain
};

struct SyntheticPacking {
  std::vector<GrainContacts> grains;
  double volume = 0.0;  // N (4/3 pi R^3) / phi [m^3] (2D: N pi R^2 / phi [m^2])
  double xi = 0.0;      // half overlap of every contact [m]
};

// Contacts at the EMT overlap with branch 2R n and lever R (the EMT's
// geometry, overlap neglected against R). dim: 2 or 3.
SyntheticPacking synthetic_packing(const Material& material, std::size_t n_grains, int z, double radius,
                                   double pressure, double phi, ContactDirections directions, std::uint64_t seed,
                                   int dim = 3);

}  // namespace granpack::theory
