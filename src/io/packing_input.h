// Opens a packing given on the command line, whatever its format: a
// granpack state file (packing.h5, recognised by its HDF5 signature) or a
// LAMMPS text dump. A dump carries no material, law or history: those come
// from the model, the masses from the material density, the history is
// empty and the neighbour skin is skin_fraction R_min.
#pragma once

#include <filesystem>

#include "io/state_file.h"

namespace granpack::io {

struct PackingModel {
  Material material;
  ContactLaw law;
  double skin_fraction = 0.1;
  int dump_dim = 3;  // a dump does not say whether it is a 2D packing
};

LoadedState load_packing(const std::filesystem::path& path, const PackingModel& model);

}  // namespace granpack::io
