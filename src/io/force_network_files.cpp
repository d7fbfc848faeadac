#include "io/force_network_files.h"

#include <fmt/format.h>

#include "io/atomic_write.h"
#include "io/lammps_dump.h"

namespace granpack::io {

void write_vtk_segments(const std::filesystem::path& path, const std::string& title, const std::vector<ForceSegment>& segments) {
  const std::size_t n = segments.size();
  std::string out = fmt::format("# vtk DataFile Version 3.0\n{}\nASCII\nDATASET POLYDATA\nPOINTS {} double\n", title, 2 * n);
  for (const auto& s : segments)
    out += fmt::format("{:.17g} {:.17g} {:.17g}\n{:.17g} {:.17g} {:.17g}\n", s.from.x(), s.from.y(), s.from.z(), s.to.x(), s.to.y(),
                       s.to.z());
  out += fmt::format("LINES {} {}\n", n, 3 * n);
  for (std::size_t k = 0; k < n; ++k) out += fmt::format("2 {} {}\n", 2 * k, 2 * k + 1);
  out += fmt::format("CELL_DATA {}\nSCALARS force double 1\nLOOKUP_TABLE default\n", n);
  for (const auto& s : segments) out += fmt::format("{:.17g}\n", s.force);
  out += "SCALARS path int 1\nLOOKUP_TABLE default\n";
  for (const auto& s : segments) out += fmt::format("{}\n", s.path);
  write_text_atomically(path, out);
}

void write_lammps_bond_data(const std::filesystem::path& path, const Cell& cell, const Particles& p,
                            const std::vector<Bond>& bonds) {
  const LammpsFrame lf = lammps_frame(cell);
  const Mat3& R = lf.upper;
  std::vector<int> molecule(p.size(), 0);
  for (const Bond& b : bonds) molecule[b.i] = molecule[b.j] = b.path + 1;
  std::string out = fmt::format("granpack force network ({} grains, {} bonds, {}D)\n\n{} atoms\n{} bonds\n1 atom types\n1 bond types\n\n",
                                p.size(), bonds.size(), cell.dim(), p.size(), bonds.size());
  out += fmt::format("0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n", R(0, 0), R(1, 1));
  out += cell.dim() == 2 ? std::string("-0.5 0.5 zlo zhi\n") : fmt::format("0 {:.17g} zlo zhi\n", R(2, 2));
  out += fmt::format("{:.17g} {:.17g} {:.17g} xy xz yz\n\nAtoms # bond\n\n", R(0, 1), R(0, 2), R(1, 2));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = lf.rotation * cell.wrap(p.position[i]);
    out += fmt::format("{} {} 1 {:.17g} {:.17g} {:.17g}\n", p.id[i], molecule[i], x.x(), x.y(), x.z());
  }
  out += "\nBonds\n\n";
  for (std::size_t k = 0; k < bonds.size(); ++k) out += fmt::format("{} 1 {} {}\n", k + 1, p.id[bonds[k].i], p.id[bonds[k].j]);
  write_text_atomically(path, out);
}

}  // namespace granpack::io
