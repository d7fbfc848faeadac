// A seeded random gas (docs/preparation.md): N grains at uniformly random
// positions in an orthorhombic cell of side ratios `aspect` (default a
// cube; a square in 2D) whose volume gives the requested packing fraction. Velocities start at zero. Overlaps are allowed unless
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
  Vec3 aspect = Vec3::Ones();  // side ratios (2D: x and y), each > 0
};

struct Gas {
  Cell cell;
  Particles particles;
};

Gas random_gas(const GasSpec& spec, const Material& material, Random& rng);

}  // namespace granpack
