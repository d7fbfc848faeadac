// Force chains by the maximum-force path (Fig. 11a, after Makse et
// al. 2000): from every grain of the top layer, follow at each grain the
// contact of largest |F| that leads downwards, and keep the paths that
// reach the bottom layer, i.e. span the sample from top to bottom.
//
// "Down" is the -axis direction in reduced coordinates: the contact from
// grain g to k leads down when (H^-1 d)_axis < 0, d = x_k - x_g (minimum
// image), so the rule holds in sheared cells. The cell is periodic, so top
// and bottom are the layers of reduced thickness h at s_axis = 1 and 0
// (h = 2 R_max / cell width along the axis unless given); a path is
// followed in unwrapped coordinates and spans when it has descended from
// its start in the top layer [1 - h, 1) to below h, i.e. through the whole
// cell. Each step goes strictly down, so a path never revisits a grain
// within one cell height. Paths that find no downward contact end there
// and are counted, not returned.
#pragma once

#include <cstdint>
#include <vector>

#include "measure/contacts.h"

namespace granpack {

struct ForceChainSettings {
  int axis = 2;                  // 0, 1, 2 = x, y, z (2D: 0 or 1)
  double layer_thickness = 0.0;  // h in reduced units; 0: 2 R_max / width
};

struct ForceChain {
  std::vector<std::uint32_t> grains;   // from top to bottom
  std::vector<std::size_t> contacts;   // index into the records; contacts[k] joins grains[k] and grains[k + 1]
  std::vector<double> descent;         // reduced height below the start after each contact (> 0, increasing)
};

struct ForceChains {
  int axis = 2;
  double layer_thickness = 0.0;
  std::size_t started = 0;           // grains in the top layer with a contact
  std::vector<ForceChain> spanning;  // paths that reached the bottom layer
};

ForceChains force_chains(const System& system, const std::vector<ContactRecord>& contacts,
                         const ForceChainSettings& settings);

// The centres along a path, unwrapped: the first grain's wrapped position,
// then each next one reached through the contact's branch vector [m].
std::vector<Vec3> chain_positions(const System& system, const std::vector<ContactRecord>& contacts, const ForceChain& chain);

}  // namespace granpack
