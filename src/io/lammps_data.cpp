#include "io/lammps_data.h"

#include <fmt/format.h>

#include "core/types.h"
#include "io/atomic_write.h"
#include "io/lammps_dump.h"

namespace granpack::io {

void write_lammps_data(const std::filesystem::path& path, const Cell& cell, const Particles& p) {
  const LammpsFrame lf = lammps_frame(cell);
  const Mat3& R = lf.upper;
  const bool plane = cell.dim() == 2;
  std::string out = fmt::format("granpack packing ({} grains, {}D)\n\n{} atoms\n1 atom types\n\n", p.size(), cell.dim(), p.size());
  out += fmt::format("0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n", R(0, 0), R(1, 1));
  out += plane ? std::string("-0.5 0.5 zlo zhi\n") : fmt::format("0 {:.17g} zlo zhi\n", R(2, 2));
  out += fmt::format("{:.17g} {:.17g} {:.17g} xy xz yz\n\nAtoms # sphere\n\n", R(0, 1), R(0, 2), R(1, 2));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = lf.rotation * cell.wrap(p.position[i]);
    const double density = p.mass[i] / (4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i]);
    out += fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i], 2.0 * p.radius[i], density, x.x(), x.y(), x.z());
  }
  out += "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 v = lf.rotation * p.velocity[i];
    const Vec3 w = lf.rotation * p.omega[i];
    out += fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i], v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
  }
  write_text_atomically(path, out);
}

void write_vtk_points(const std::filesystem::path& path, const Cell& cell, const Particles& p) {
  std::string out = fmt::format("# vtk DataFile Version 3.0\ngranpack packing\nASCII\nDATASET POLYDATA\nPOINTS {} double\n", p.size());
  for (const auto& x : p.position) {
    const Vec3 w = cell.wrap(x);
    out += fmt::format("{:.17g} {:.17g} {:.17g}\n", w.x(), w.y(), w.z());
  }
  out += fmt::format("VERTICES {} {}\n", p.size(), 2 * p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out += fmt::format("1 {}\n", i);
  out += fmt::format("POINT_DATA {}\nSCALARS radius double 1\nLOOKUP_TABLE default\n", p.size());
  for (double r : p.radius) out += fmt::format("{:.17g}\n", r);
  const std::pair<const char*, const std::vector<Vec3>*> vectors[] = {
      {"velocity", &p.velocity}, {"omega", &p.omega}, {"force", &p.force}};
  for (const auto& [name, values] : vectors) {
    out += fmt::format("VECTORS {} double\n", name);
    for (const auto& v : *values) out += fmt::format("{:.17g} {:.17g} {:.17g}\n", v.x(), v.y(), v.z());
  }
  write_text_atomically(path, out);
}

}  // namespace granpack::io
