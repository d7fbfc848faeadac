// LAMMPS data files (`read_data`, atom_style sphere) and legacy VTK point
// files, written from a packing: the first feeds Debian's LAMMPS the exact
// configuration granpack holds (validation and benchmarks, bench/peers),
// the second is for ParaView. Both use the frame of lammps_dump.h.
#pragma once

#include <filesystem>

#include "core/cell.h"
#include "core/particles.h"

namespace granpack::io {

// Atoms: id type diameter density x y z; Velocities: id vx vy vz wx wy wz.
void write_lammps_data(const std::filesystem::path& path, const Cell& cell, const Particles& particles);

// Legacy VTK POLYDATA: points with radius, velocity, omega, force.
void write_vtk_points(const std::filesystem::path& path, const Cell& cell, const Particles& particles);

}  // namespace granpack::io
