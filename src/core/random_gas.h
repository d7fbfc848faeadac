// A seeded random gas (SPEC §4 step 1): N grains at uniformly random
// positions in a cubic (square in 2D) cell whose side gives the requested
// packing fraction. Velocities start at zero. Overlaps are allowed unless
// non_overlapping is set: then grains are placed by random sequential
// addition (a rejected position is drawn again), which works up to
// phi of about 0.3 in 3D (RSA jams near 0.38) and 0.5 in 2D.
#pragma once

#include "core/cell.h"
#include "core/material.h"
#include "core/particles.h"
#include "core/random.h"
#include "core/size_distribution.h"

namespace granpack {

struct GasSpec {
  std::size_t n = 1000;
  int dim = 3;
  double packing_fraction = 0.3;
  SizeDistribution radii;
  bool non_overlapping = false;
};

struct Gas {
  Cell cell;
  Particles particles;
};

Gas random_gas(const GasSpec& spec, const Material& material, Random& rng);

}  // namespace granpack
