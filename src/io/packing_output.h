// Writes a packing in the format its file name's extension names: .h5
// (granpack state, io/state_file.h), .dump or .lammpstrj (LAMMPS dump),
// .data (LAMMPS data file) or .vtk (ParaView points). Shared by `granpack
// convert` and granpack.Packing.write.
#pragma once

#include <filesystem>
#include <string>

#include "io/state_file.h"

namespace granpack::io {

// InputError, naming `option` (the argument that gave the path), for an
// unknown extension or a directory that does not exist.
void write_packing(const std::filesystem::path& path, const System& system, const RunRecord& record, const std::string& option);

}  // namespace granpack::io
