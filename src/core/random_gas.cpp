#include "core/random_gas.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

namespace {

// Random sequential addition with a uniform grid of bins (width >= 2 R_max).
void place_without_overlap(const GasSpec& spec, const Cell& cell, Particles& p, Random& rng) {
  const double side = cell.matrix()(0, 0);
  const int bins = std::max(1, static_cast<int>(side / (2.0 * p.max_radius())));
  const int zbins = spec.dim == 3 ? bins : 1;
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(bins * bins * zbins));
  auto bin_of = [&](double s) { return std::min(bins - 1, static_cast<int>(s * bins)); };
  constexpr int kAttemptsPerGrain = 100000;
  for (std::size_t i = 0; i < spec.n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerGrain && !placed; ++attempt) {
      const Vec3 s(rng.uniform(), rng.uniform(), spec.dim == 3 ? rng.uniform() : 0.0);
      const Vec3 x = cell.cartesian(s);
      const int b[3] = {bin_of(s.x()), bin_of(s.y()), spec.dim == 3 ? bin_of(s.z()) : 0};
      placed = true;
      for (int dz = (spec.dim == 3 ? -1 : 0); dz <= (spec.dim == 3 ? 1 : 0) && placed; ++dz)
        for (int dy = -1; dy <= 1 && placed; ++dy)
          for (int dx = -1; dx <= 1 && placed; ++dx) {
            const int cx = (b[0] + dx + bins) % bins, cy = (b[1] + dy + bins) % bins, cz = (b[2] + dz + zbins) % zbins;
            for (std::size_t j : grid[static_cast<std::size_t>((cz * bins + cy) * bins + cx)])
              if (cell.minimum_image(p.position[j] - x).norm() < p.radius[i] + p.radius[j]) {
                placed = false;
                break;
              }
          }
      if (placed) {
        p.position[i] = x;
        grid[static_cast<std::size_t>((b[2] * bins + b[1]) * bins + b[0])].push_back(i);
      }
    }
    if (!placed)
      throw InputError(fmt::format("cannot place {} grains without overlap at initial packing fraction {} (placed {}); "
                                   "lower the initial packing fraction",
                                   spec.n, spec.packing_fraction, i));
  }
}

}  // namespace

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
  if (spec.non_overlapping) {
    place_without_overlap(spec, cell, p, rng);
    return Gas{cell, std::move(p)};
  }
  for (std::size_t i = 0; i < spec.n; ++i) {
    Vec3 s(rng.uniform(), rng.uniform(), spec.dim == 3 ? rng.uniform() : 0.0);
    p.position[i] = cell.cartesian(s);
  }
  return Gas{cell, std::move(p)};
}

}  // namespace granpack
