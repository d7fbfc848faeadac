// Files of a force network or of force chains (Fig. 11), for ParaView
// and OVITO:
//   - legacy VTK POLYDATA, one line cell per contact (its two grain
//     centres; the second is the first plus the branch vector, so a contact
//     across the periodic boundary is drawn whole), with the contact force
//     |F| [N] and a path index (-1: not on a path) as CELL_DATA;
//   - a LAMMPS data file (atom_style bond: id molecule type x y z, then the
//     Bonds section) whose bonds are the contacts; molecule = path index + 1
//     (0: none). Same frame as lammps_dump.h (H = Q R written as R).
// The grains themselves go to a LAMMPS dump (lammps_dump.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/cell.h"
#include "core/particles.h"

namespace granpack::io {

struct ForceSegment {
  Vec3 from, to;  // [m]
  double force;   // |F| [N]
  int path = -1;
};

void write_vtk_segments(const std::filesystem::path& path, const std::string& title, const std::vector<ForceSegment>& segments);

struct Bond {
  std::uint32_t i, j;  // grain indices
  int path = -1;
};

void write_lammps_bond_data(const std::filesystem::path& path, const Cell& cell, const Particles& particles,
                            const std::vector<Bond>& bonds);

}  // namespace granpack::io
