// Volume fraction phi (docs/conventions.md "Measurements"): sum of grain
// volumes (cross-section areas in 2D) over the cell volume (area); overlaps
// are not subtracted.
#pragma once

#include "dynamics/system.h"

namespace granpack {

inline double packing_fraction(const System& system) {
  return system.particles().solid_volume(system.dim()) / system.cell().volume();
}

}  // namespace granpack
