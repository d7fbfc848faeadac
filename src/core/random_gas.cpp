#include "core/random_gas.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

namespace {

// Random sequential addition with a grid of bins (width >= 2 R_max along each axis).
void place_without_overlap(const GasSpec& spec, const Cell& cell, Particles& p, Random& rng) {
  int nb[3];
  for (int a = 0; a < 3; ++a) nb[a] = std::max(1, static_cast<int>(cell.matrix()(a, a) / (2.0 * p.max_radius())));
  if (spec.dim == 2) nb[2] = 1;
  const int bins = nb[0], ybins = nb[1], zbins = nb[2];
  std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(bins * ybins * zbins));
  auto bin_of = [&](double s, int axis) { return std::min(nb[axis] - 1, static_cast<int>(s * nb[axis])); };
  constexpr int kAttemptsPerGrain = 100000;
  for (std::size_t i = 0; i < spec.n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerGrain && !placed; ++attempt) {
      const Vec3 s(rng.uniform(), rng.uniform(), spec.dim == 3 ? rng.uniform() : 0.0);
      const Vec3 x = cell.cartesian(s);
      const int b[3] = {bin_of(s.x(), 0), bin_of(s.y(), 1), spec.dim == 3 ? bin_of(s.z(), 2) : 0};
      placed = true;
      for (int dz = (spec.dim == 3 ? -1 : 0); dz <= (spec.dim == 3 ? 1 : 0) && placed; ++dz)
        for (int dy = -1; dy <= 1 && placed; ++dy)
          for (int dx = -1; dx <= 1 && placed; ++dx) {
            const int cx = (b[0] + dx + bins) % bins, cy = (b[1] + dy + ybins) % ybins, cz = (b[2] + dz + zbins) % zbins;
            for (std::size_t j : grid[static_cast<std::size_t>((cz * ybins + cy) * bins + cx)])
              if (cell.minimum_image(p.position[j] - x).norm() < p.radius[i] + p.radius[j]) {
                placed = false;
                break;
              }
          }
      if (placed) {
        p.position[i] = x;
        grid[static_cast<std::size_t>((b[2] * ybins + b[1]) * bins + b[0])].push_back(i);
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

  for (int a = 0; a < spec.dim; ++a)
    if (!(spec.aspect[a] > 0.0) || !std::isfinite(spec.aspect[a]))
      throw InputError(fmt::format("aspect ratio {} along axis {}: each side ratio must be a finite number > 0", spec.aspect[a], a));
  double product = 1.0;
  for (int a = 0; a < spec.dim; ++a) product *= spec.aspect[a];
  // Sides aspect_a s with prod_a (aspect_a s) = V.
  const double scale = std::pow(p.solid_volume(spec.dim) / spec.packing_fraction / product, 1.0 / spec.dim);
  Mat3 H = Mat3::Identity();
  for (int a = 0; a < spec.dim; ++a) H(a, a) = spec.aspect[a] * scale;
  Cell cell(spec.dim, H);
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
