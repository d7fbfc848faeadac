// Periodic copies of a packing: a cell `copies` times larger along each
// edge, and every grain repeated at each lattice translation of the old
// cell (ids renumbered: copy c of grain id holds c * (max id + 1) + id).
// Each copy sees the same neighbours as the original, so the tiled packing
// is in equilibrium exactly as far as its tile is, at the same pressure and
// packing fraction; its vibrations are the tile's, plus those the larger
// cell newly allows. Used to build large benchmark packings from a prepared
// small one (docs/performance.md "A million grains").
#pragma once

#include <array>

#include "core/cell.h"
#include "core/particles.h"

namespace granpack {

struct TiledPacking {
  Cell cell;
  Particles particles;
};

// copies: >= 1 along each edge; 1 along z in 2D. Throws InputError otherwise.
TiledPacking tile_packing(const Cell& cell, const Particles& particles, const std::array<int, 3>& copies);

}  // namespace granpack
