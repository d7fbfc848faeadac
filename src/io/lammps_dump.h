// LAMMPS text dumps (`dump custom`), read and written, so that packings go
// to and from LAMMPS, OVITO and ParaView (docs/cli.md "Files").
//
// Columns written: id type radius x y z vx vy vz omegax omegay omegaz fx fy fz.
// Columns read: id, x y z, radius (or diameter) are required; type, vx..,
// omegax.., fx.. are optional. Positions may lie slightly outside the box
// (LAMMPS wraps only at re-neighbouring); they are wrapped, but a grain more
// than half a cell outside is refused as a sign of a wrong box.
//
// Cell: LAMMPS's restricted triclinic box has a = (lx,0,0), b = (xy,ly,0),
// c = (xz,yz,lz), i.e. an upper-triangular H. A general granpack H = Q R is
// written as R, with all positions and vectors rotated by Q^T (QR with a
// positive diagonal), which changes no distance, force or stress invariant.
#pragma once

#include <filesystem>
#include <string>

#include "core/cell.h"
#include "core/particles.h"

namespace granpack::io {

struct DumpFrame {
  std::int64_t timestep = 0;
  Cell cell = Cell::cube(3, 1.0);
  Particles particles;  // mass and inertia are not in a dump: callers assign them
  bool has_velocities = false;
};

// dim = 2 reads a 2D (plane z = 0) packing: the z bounds are ignored.
// Throws InputError naming the file, the line and what was expected.
DumpFrame read_lammps_dump(const std::filesystem::path& path, int dim);

// Atomic; writes the first frame of a new file.
void write_lammps_dump(const std::filesystem::path& path, const Cell& cell, const Particles& particles,
                       std::int64_t timestep);

// The rotation Q^T and the upper-triangular cell R with H = Q R.
struct LammpsFrame {
  Mat3 rotation;      // Q^T: maps granpack vectors to LAMMPS's frame
  Mat3 upper;         // R
};
LammpsFrame lammps_frame(const Cell& cell);

// The cell matrix of a LAMMPS box with edges lo..hi and tilts (2D: the z
// extent ignored, H_zz = 1), and what is wrong with it (empty: nothing).
Mat3 lammps_cell_matrix(int dim, const double lo[3], const double hi[3], double xy, double xz, double yz);
std::string lammps_cell_problem(int dim, const Mat3& H);

}  // namespace granpack::io
