#include "core/random_gas.h"

#include <cmath>
#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

Gas random_gas(const GasSpec& spec, const Material& material, Random& rng) {
  if (spec.n == 0) throw InputError("N = 0: need at least one grain");
  if (!(spec.packing_fraction > 0.0 && spec.packing_fraction < 1.0))
    throw InputError(fmt::format("initial packing fraction = {}: must lie in (0, 1)", spec.packing_fraction));
  material.validate();

  Particles p;
  p.resize(spec.n);
  p.radius = spec.radii.sample(spec.n, rng);
  p.assign_mass(material);
  for (std::size_t i = 0; i < spec.n; ++i) p.id[i] = static_cast<Index>(i) + 1;

  const double side = std::pow(p.solid_volume(spec.dim) / spec.packing_fraction, 1.0 / spec.dim);
  Cell cell = Cell::cube(spec.dim, side);
  for (std::size_t i = 0; i < spec.n; ++i) {
    Vec3 s(rng.uniform(), rng.uniform(), spec.dim == 3 ? rng.uniform() : 0.0);
    p.position[i] = cell.cartesian(s);
  }
  return Gas{cell, std::move(p)};
}

}  // namespace granpack
