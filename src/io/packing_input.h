// Opens a packing given on the command line, whatever its format: a
// granpack state file (packing.h5, recognised by its HDF5 signature), a
// LAMMPS data file (atom_style sphere; by its extension .data or .lmp) or a
// LAMMPS text dump. Dumps and data files carry no law or history: those
// come from the model, the history is empty and the neighbour skin is
// skin_fraction R_min. A dump's masses come from the material density, a
// data file's from its own (the density column; the material's density is
// set to it). Their dimension is the caller's, or the file's own.
#pragma once

#include <filesystem>
#include <optional>

#include "io/model_config.h"
#include "io/state_file.h"

namespace granpack::io {

struct PackingModel {
  Material material;
  ContactLaw law;
  double skin_fraction = 0.1;
  // The dimension of a dump or data file; unset: its own (dump_dimension).
  std::optional<int> dump_dim;
  // The command line's --alpha, --friction-coefficient, --tangential: a
  // state file carries its own law, and these, where given, change it.
  ModelOverrides law_overrides;
};

LoadedState load_packing(const std::filesystem::path& path, const PackingModel& model);

// The dimension of a LAMMPS dump or data file (data: is_lammps_data_path):
// what granpack's data files say in their title ("granpack packing (N
// grains, 2D)"), else 2 when every grain has z = 0 (a packing in the plane:
// LAMMPS's own 2D runs, granpack's 2D dumps), else 3.
int dump_dimension(const std::filesystem::path& path, bool data);

}  // namespace granpack::io
