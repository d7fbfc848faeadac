// Grain radius distributions (docs/physics.md "Grains"). Default: bidisperse,
// half the grains R1 = 0.105 mm and half R2 = 0.095 mm (the paper's choice).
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

  static Kind parse_kind(const std::string& name);  // throws InputError
  static std::string kind_name(Kind kind);
  void validate() const;
  // N radii; bidisperse fractions are exact (round(fraction_r1 * N) grains of r1).
  std::vector<double> sample(std::size_t n, Random& rng) const;
};

}  // namespace granpack
