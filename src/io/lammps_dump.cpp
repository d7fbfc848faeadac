#include "io/lammps_dump.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_set>

#include "core/error.h"
#include "core/memory_estimate.h"
#include "io/atomic_write.h"
#include "io/line_reader.h"
#include "io/packing_checks.h"

namespace granpack::io {

namespace {

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

LammpsFrame lammps_frame(const Cell& cell) {
  Eigen::HouseholderQR<Mat3> qr(cell.matrix());
  Mat3 Q = qr.householderQ();
  Mat3 R = Q.transpose() * cell.matrix();
  for (int k = 0; k < 3; ++k)  // make the diagonal positive
    if (R(k, k) < 0.0) {
      Q.col(k) = -Q.col(k);
      R.row(k) = -R.row(k);
    }
  for (int r = 1; r < 3; ++r)
    for (int c = 0; c < r; ++c) R(r, c) = 0.0;
  return {Q.transpose(), R};
}

Mat3 lammps_cell_matrix(int dim, const double lo[3], const double hi[3], double xy, double xz, double yz) {
  Mat3 H;
  H << hi[0] - lo[0], xy, xz, 0.0, hi[1] - lo[1], yz, 0.0, 0.0, hi[2] - lo[2];
  if (dim == 2) {  // 2D mode: the z extent of LAMMPS's box is not a cell length
    H(0, 2) = H(1, 2) = 0.0;
    H(2, 2) = 1.0;
  }
  return H;
}

std::string lammps_cell_problem(int dim, const Mat3& H) {
  for (int k = 0; k < dim; ++k)
    if (!(H(k, k) > 0.0) || !std::isfinite(H(k, k))) return fmt::format("box length {} along axis {} must be > 0", H(k, k), k);
  if (const std::string problem = cell_problem(dim, H); !problem.empty()) return "box bounds: " + problem;
  return {};
}

DumpFrame read_lammps_dump(const std::filesystem::path& path, int dim) {
  if (dim != 2 && dim != 3) throw InputError(fmt::format("dim = {}: allowed 2 or 3", dim));
  LineReader in(path, "LAMMPS dump");
  if (!starts_with(in.next("ITEM: TIMESTEP"), "ITEM: TIMESTEP")) in.fail("expected 'ITEM: TIMESTEP' (not a LAMMPS dump?)");
  DumpFrame frame;
  frame.timestep = in.integer(in.words("the timestep", 1)[0], "timestep");
  if (!starts_with(in.next("ITEM: NUMBER OF ATOMS"), "ITEM: NUMBER OF ATOMS")) in.fail("expected 'ITEM: NUMBER OF ATOMS'");
  const long long count = in.integer(in.words("the number of atoms", 1)[0], "number of atoms");
  if (count <= 0) in.fail(fmt::format("number of atoms = {}: need at least one grain", count));
  const std::string box = in.next("ITEM: BOX BOUNDS");
  if (!starts_with(box, "ITEM: BOX BOUNDS")) in.fail("expected 'ITEM: BOX BOUNDS'");
  if (box.find("pp pp pp") == std::string::npos && dim == 3) in.fail("granpack needs a box periodic in x, y, z ('pp pp pp')");
  const bool triclinic = box.find("xy") != std::string::npos;
  double lo[3], hi[3], tilt[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const auto w = in.words(triclinic ? "lo hi tilt" : "lo hi", triclinic ? 3 : 2);
    const char* axis[] = {"x", "y", "z"};
    lo[k] = in.real(w[0], fmt::format("box {}lo", axis[k]));
    hi[k] = in.real(w[1], fmt::format("box {}hi", axis[k]));
    if (triclinic) tilt[k] = in.real(w[2], fmt::format("box tilt {}", k == 0 ? "xy" : k == 1 ? "xz" : "yz"));
  }
  const double xy = tilt[0], xz = tilt[1], yz = tilt[2];
  if (triclinic) {  // bounds -> box edges (LAMMPS Howto triclinic)
    lo[0] -= std::min({0.0, xy, xz, xy + xz});
    hi[0] -= std::max({0.0, xy, xz, xy + xz});
    lo[1] -= std::min(0.0, yz);
    hi[1] -= std::max(0.0, yz);
  }
  const Mat3 H = lammps_cell_matrix(dim, lo, hi, xy, xz, yz);
  if (const std::string problem = lammps_cell_problem(dim, H); !problem.empty()) in.fail(problem);
  frame.cell = Cell(dim, H);
  const Vec3 origin(lo[0], lo[1], dim == 3 ? lo[2] : 0.0);

  const std::string header = in.next("ITEM: ATOMS");
  if (!starts_with(header, "ITEM: ATOMS")) in.fail("expected 'ITEM: ATOMS ...'");
  std::map<std::string, std::size_t> column;
  std::vector<std::string> names;
  {
    std::istringstream s(header.substr(11));
    for (std::string name; s >> name; names.push_back(name))
      if (!column.emplace(name, names.size()).second) in.fail(fmt::format("column '{}' appears twice", name));
  }
  auto has = [&](const char* c) { return column.count(c) > 0; };
  for (const char* required : {"id", "x", "y", "z"})
    if (!has(required)) in.fail(fmt::format("column '{}' is required (columns: id x y z radius|diameter ...)", required));
  if (!has("radius") && !has("diameter")) in.fail("column 'radius' or 'diameter' is required");
  frame.has_velocities = has("vx") && has("vy") && has("vz");
  // Each atom line holds at least one character and a separator per column:
  // a count the file cannot hold is refused before anything is allocated.
  const auto n = static_cast<std::size_t>(count);
  if (n > in.file_size() / (2 * names.size()))
    in.fail(fmt::format("number of atoms = {}, but the file ({} bytes) can hold at most {} atom lines of {} columns "
                        "(truncated dump?)",
                        count, in.file_size(), in.file_size() / (2 * names.size()), names.size()));

  require_memory(fmt::format("{}: {} atoms", path.string(), n), system_memory(static_cast<double>(n), dim));
  Particles& p = frame.particles;
  p.resize(n);
  std::unordered_set<Index> seen;
  std::vector<double> v(names.size());
  auto vec = [&](const char* a, const char* b, const char* c) {
    return has(a) ? Vec3(v[column[a]], v[column[b]], v[column[c]]) : Vec3::Zero();
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto w = in.words(fmt::format("atom {} of {}", i + 1, n), names.size());
    for (std::size_t k = 0; k < w.size(); ++k) v[k] = in.real(w[k], fmt::format("column '{}'", names[k]));
    const double id = v[column["id"]];
    // Ids are integers that a double holds exactly (|id| < 2^53).
    if (!(std::abs(id) < 9007199254740992.0) || std::floor(id) != id) in.fail(fmt::format("id {} is not an integer", id));
    p.id[i] = static_cast<Index>(id);
    if (!seen.insert(p.id[i]).second) in.fail(fmt::format("duplicate atom id {}", p.id[i]));
    p.radius[i] = has("radius") ? v[column["radius"]] : 0.5 * v[column["diameter"]];
    const Vec3 x = vec("x", "y", "z") - origin;
    if (const std::string problem = grain_problem(frame.cell, p.radius[i], x); !problem.empty())
      in.fail(fmt::format("atom id {}: {}", p.id[i], problem));
    p.position[i] = frame.cell.wrap(x);
    p.velocity[i] = vec("vx", "vy", "vz");
    p.omega[i] = vec("omegax", "omegay", "omegaz");
    p.force[i] = vec("fx", "fy", "fz");
  }
  return frame;
}

void write_lammps_dump(const std::filesystem::path& path, const Cell& cell, const Particles& particles,
                       std::int64_t timestep) {
  const LammpsFrame lf = lammps_frame(cell);
  const Mat3& R = lf.upper;
  std::string out;
  out.reserve(200 * particles.size() + 400);
  const double xy = R(0, 1), xz = R(0, 2), yz = R(1, 2);
  const bool triclinic = xy != 0.0 || xz != 0.0 || yz != 0.0;
  const bool plane = cell.dim() == 2;
  const double zlo = plane ? -0.5 * R(2, 2) : 0.0, zhi = plane ? 0.5 * R(2, 2) : R(2, 2);
  out += fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", timestep, particles.size());
  if (triclinic) {
    out += "ITEM: BOX BOUNDS xy xz yz pp pp pp\n";
    out += fmt::format("{:.17g} {:.17g} {:.17g}\n", std::min({0.0, xy, xz, xy + xz}), R(0, 0) + std::max({0.0, xy, xz, xy + xz}), xy);
    out += fmt::format("{:.17g} {:.17g} {:.17g}\n", std::min(0.0, yz), R(1, 1) + std::max(0.0, yz), xz);
    out += fmt::format("{:.17g} {:.17g} {:.17g}\n", zlo, zhi, yz);
  } else {
    out += "ITEM: BOX BOUNDS pp pp pp\n";
    out += fmt::format("0 {:.17g}\n0 {:.17g}\n{:.17g} {:.17g}\n", R(0, 0), R(1, 1), zlo, zhi);
  }
  out += "ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz fx fy fz\n";
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const Vec3 x = lf.rotation * cell.wrap(particles.position[i]);
    const Vec3 v = lf.rotation * particles.velocity[i];
    const Vec3 w = lf.rotation * particles.omega[i];
    const Vec3 f = lf.rotation * particles.force[i];
    out += fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                       particles.id[i], particles.radius[i], x.x(), x.y(), x.z(), v.x(), v.y(), v.z(), w.x(), w.y(),
                       w.z(), f.x(), f.y(), f.z());
  }
  write_text_atomically(path, out);
}

}  // namespace granpack::io
