// Grain radius distributions (docs/physics.md "Grains"). Defaults, both with
// a mean radius of 0.1 mm: in 3D bidisperse, half the grains R1 = 0.105 mm
// and half R2 = 0.095 mm (the paper's choice); in 2D bidisperse with a
// diameter ratio of 1.4, half 0.1167 mm and half 0.0833 mm (O'Hern, Silbert,
// Liu and Nagel, Phys. Rev. E 68, 011306 (2003)): discs of the 3D ratio
// crystallise in the plane, these stay amorphous (measure/structure.h).
#pragma once

#include <string>
#include <vector>

#include "core/random.h"

namespace granpack {

struct SizeDistribution {
  enum class Kind { Bidisperse, Monodisperse, Uniform, Lognormal };
  Kind kind = Kind::Bidisperse;
  double r1 = 0.105e-3;         // bidisperse first radius; monodisperse radius; uniform min; lognormal median [m]
  double r2 = 0.095e-3;         // bidisperse second radius; uniform max [m]
  double fraction_r1 = 0.5;     // bidisperse number fraction of r1
  double lognormal_sigma = 0.1; // standard deviation of ln R

  // The default of a dimension (above); SizeDistribution{} is the 3D one.
  static SizeDistribution default_for(int dim);
  static Kind parse_kind(const std::string& name);  // throws InputError
  static std::string kind_name(Kind kind);
  void validate() const;
  // The mean radius [m] (lognormal: r1 exp(sigma^2 / 2)).
  double mean_radius() const;
  // N radii; bidisperse fractions are exact (round(fraction_r1 * N) grains of r1).
  std::vector<double> sample(std::size_t n, Random& rng) const;
};

}  // namespace granpack
