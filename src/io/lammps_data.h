// LAMMPS data files (`read_data`, atom_style sphere), written from a
// packing and read back, and legacy VTK point files for ParaView. A data
// file feeds Debian's LAMMPS the exact configuration granpack holds
// (validation and benchmarks, bench/peers), and brings a LAMMPS
// configuration in. Both use the frame of lammps_dump.h.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/cell.h"
#include "core/particles.h"
#include "io/lammps_dump.h"

namespace granpack::io {

// What a deck adds to the atoms (protocol/lammps_pulse.h): a type per grain
// (from 1; empty: all type 1), and integer columns per grain written as the
// section `section` ("id value value ..."), which `read_data FILE fix ID
// NULL section` reads into the deck's `fix ID all property/atom i_...`.
struct LammpsAtomLabels {
  std::vector<int> type;
  std::string section;
  std::vector<std::vector<int>> columns;  // columns[c][grain]
};

// Atoms: id type diameter density x y z; Velocities: id vx vy vz wx wy wz.
void write_lammps_data(const std::filesystem::path& path, const Cell& cell, const Particles& particles,
                       const LammpsAtomLabels& labels = {});

// Reads what write_lammps_data writes, and LAMMPS's own data files of
// atom_style sphere: the header's atom count and box (xlo xhi, ylo yhi,
// zlo zhi, xy xz yz), then the sections Atoms (id type diameter density x y
// z, image flags optional and ignored: positions are wrapped), Velocities
// (optional: id vx vy vz wx wy wz) and Masses (ignored: sphere atoms carry
// their density). Every atom must have the same density (to 1e-9
// relative); the first atom's is returned in `density`, the material's
// density of the grains. dim = 2: a plane packing, z bounds ignored.
// InputError naming the file, the line and what was expected.
// A path granpack reads and writes as a LAMMPS data file: .data or .lmp.
bool is_lammps_data_path(const std::filesystem::path& path);

struct DataFrame {
  DumpFrame frame;
  double density = 0.0;  // [kg/m^3]
};
DataFrame read_lammps_data(const std::filesystem::path& path, int dim);

// Legacy VTK POLYDATA: points with radius, velocity, omega, force.
void write_vtk_points(const std::filesystem::path& path, const Cell& cell, const Particles& particles);

}  // namespace granpack::io
