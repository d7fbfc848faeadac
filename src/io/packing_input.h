// Opens a packing given on the command line, whatever its format: a
// granpack state file (packing.h5, recognised by its HDF5 signature), a
// LAMMPS data file (atom_style sphere; by its extension .data or .lmp) or a
// LAMMPS text dump. Dumps and data files carry no law or history: those
// come from the model, the history is empty and the neighbour skin is
// skin_fraction R_min. A dump's masses come from the material density, a
// data file's from its own (the density column; the material's density is
// set to it).
#pragma once

#include <filesystem>

#include "io/model_config.h"
#include "io/state_file.h"

namespace granpack::io {

struct PackingModel {
  Material material;
  ContactLaw law;
  double skin_fraction = 0.1;
  int dump_dim = 3;  // a dump or data file does not say whether it is a 2D packing
  // The command line's --alpha, --friction-coefficient, --tangential: a
  // state file carries its own law, and these, where given, change it.
  ModelOverrides law_overrides;
};

LoadedState load_packing(const std::filesystem::path& path, const PackingModel& model);

}  // namespace granpack::io
