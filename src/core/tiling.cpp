#include "core/tiling.h"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.h"

namespace granpack {

TiledPacking tile_packing(const Cell& cell, const Particles& particles, const std::array<int, 3>& copies) {
  for (int k = 0; k < 3; ++k)
    if (copies[k] < 1) throw InputError(fmt::format("tiling: {} copies along edge {}; need at least 1", copies[k], k));
  if (cell.dim() == 2 && copies[2] != 1) throw InputError("tiling: a 2D packing has one layer; copies along z must be 1");
  const std::size_t n = particles.size();
  const std::size_t count = static_cast<std::size_t>(copies[0]) * static_cast<std::size_t>(copies[1]) *
                            static_cast<std::size_t>(copies[2]);
  const Index stride = particles.id.empty() ? 0 : *std::max_element(particles.id.begin(), particles.id.end()) + 1;

  Mat3 H = cell.matrix();
  for (int k = 0; k < 3; ++k) H.col(k) *= copies[k];
  TiledPacking out{Cell(cell.dim(), H), Particles{}};
  Particles& p = out.particles;
  p.resize(n * count);
  std::size_t c = 0;
  for (int a = 0; a < copies[0]; ++a)
    for (int b = 0; b < copies[1]; ++b)
      for (int z = 0; z < copies[2]; ++z, ++c) {
        const Vec3 shift = cell.image_shift({a, b, z});
        for (std::size_t i = 0; i < n; ++i) {
          const std::size_t k = c * n + i;
          p.id[k] = static_cast<Index>(c) * stride + particles.id[i];
          p.radius[k] = particles.radius[i];
          p.mass[k] = particles.mass[i];
          p.inertia[k] = particles.inertia[i];
          p.position[k] = particles.position[i] + shift;
          p.velocity[k] = particles.velocity[i];
          p.omega[k] = particles.omega[i];
          p.force[k] = particles.force[i];
          p.torque[k] = particles.torque[i];
        }
      }
  return out;
}

}  // namespace granpack
