#include "io/lammps_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "core/memory_estimate.h"
#include "core/types.h"
#include "io/atomic_write.h"
#include "io/line_reader.h"
#include "io/packing_checks.h"

namespace granpack::io {

void write_lammps_data(const std::filesystem::path& path, const Cell& cell, const Particles& p, const LammpsAtomLabels& labels) {
  const LammpsFrame lf = lammps_frame(cell);
  const Mat3& R = lf.upper;
  const bool plane = cell.dim() == 2;
  if (!labels.type.empty() && labels.type.size() != p.size())
    throw std::logic_error("write_lammps_data: one type per grain");
  for (const auto& column : labels.columns)
    if (column.size() != p.size()) throw std::logic_error("write_lammps_data: one value per grain in every column");
  const auto type = [&](std::size_t i) { return labels.type.empty() ? 1 : labels.type[i]; };
  int types = 1;
  for (int t : labels.type) types = std::max(types, t);
  std::string out = fmt::format("granpack packing ({} grains, {}D)\n\n{} atoms\n{} atom types\n\n", p.size(), cell.dim(),
                                p.size(), types);
  out += fmt::format("0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n", R(0, 0), R(1, 1));
  out += plane ? std::string("-0.5 0.5 zlo zhi\n") : fmt::format("0 {:.17g} zlo zhi\n", R(2, 2));
  out += fmt::format("{:.17g} {:.17g} {:.17g} xy xz yz\n\nAtoms # sphere\n\n", R(0, 1), R(0, 2), R(1, 2));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = lf.rotation * cell.wrap(p.position[i]);
    const double density = p.mass[i] / (4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i]);
    out += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i], type(i), 2.0 * p.radius[i], density, x.x(),
                       x.y(), x.z());
  }
  out += "\nVelocities\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 v = lf.rotation * p.velocity[i];
    const Vec3 w = lf.rotation * p.omega[i];
    out += fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", p.id[i], v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
  }
  if (!labels.columns.empty()) {
    out += fmt::format("\n{}\n\n", labels.section);
    for (std::size_t i = 0; i < p.size(); ++i) {
      out += fmt::format("{}", p.id[i]);
      for (const auto& column : labels.columns) out += fmt::format(" {}", column[i]);
      out += "\n";
    }
  }
  write_text_atomically(path, out);
}

namespace {

constexpr double kDensityTolerance = 1e-9;  // relative

std::vector<std::string> split(const std::string& line) {
  std::istringstream s(line.substr(0, line.find('#')));
  std::vector<std::string> out;
  for (std::string w; s >> w;) out.push_back(w);
  return out;
}

// The section keyword a line starts, or empty.
std::string section_of(const std::string& line) {
  const std::vector<std::string> w = split(line);
  if (w.empty()) return {};
  for (const char* known : {"Atoms", "Velocities", "Masses"})
    if (w.size() == 1 && w[0] == known) return known;
  return std::isalpha(static_cast<unsigned char>(w[0][0])) ? w[0] : std::string();
}

struct DataHeader {
  long long atoms = -1;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, xy = 0, xz = 0, yz = 0;
  bool box[3] = {false, false, false};
  long long types = 0;
  std::string first_section, first_section_line;
};

DataHeader read_header(LineReader& in) {
  in.next("the title line");
  DataHeader h;
  const char* axis[] = {"x", "y", "z"};
  while (const std::optional<std::string> line = in.maybe_next()) {
    const std::vector<std::string> w = split(*line);
    if (w.empty()) continue;
    if (!section_of(*line).empty()) {
      h.first_section = section_of(*line);
      h.first_section_line = *line;
      return h;
    }
    if (w.size() == 2 && w[1] == "atoms") {
      h.atoms = in.integer(w[0], "atoms");
    } else if (w.size() == 3 && w[1] == "atom" && w[2] == "types") {
      h.types = in.integer(w[0], "atom types");
    } else if (w.size() == 4 && w[2].size() == 3 && w[2].substr(1) == "lo" && w[3].size() == 3 && w[3].substr(1) == "hi" &&
               w[2][0] == w[3][0] && w[2][0] >= 'x' && w[2][0] <= 'z') {
      const int k = w[2][0] - 'x';
      h.lo[k] = in.real(w[0], fmt::format("box {}lo", axis[k]));
      h.hi[k] = in.real(w[1], fmt::format("box {}hi", axis[k]));
      h.box[k] = true;
    } else if (w.size() == 6 && w[3] == "xy" && w[4] == "xz" && w[5] == "yz") {
      h.xy = in.real(w[0], "tilt xy");
      h.xz = in.real(w[1], "tilt xz");
      h.yz = in.real(w[2], "tilt yz");
    } else {
      // Other header keywords (bonds, extra/..., ellipsoids, ...) describe
      // other atom styles: refused rather than misread.
      in.fail(fmt::format("'{}': not a header line granpack reads (N atoms, N atom types, xlo xhi, ylo yhi, zlo zhi, "
                          "xy xz yz)",
                          *line));
    }
  }
  in.fail("no Atoms section");
}

}  // namespace

bool is_lammps_data_path(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  return ext == ".data" || ext == ".lmp";
}

DataFrame read_lammps_data(const std::filesystem::path& path, int dim) {
  if (dim != 2 && dim != 3) throw InputError(fmt::format("dim = {}: allowed 2 or 3", dim));
  LineReader in(path, "LAMMPS data file");
  const DataHeader h = read_header(in);
  if (h.atoms <= 0) in.fail(fmt::format("{} atoms: need the header line 'N atoms' with N >= 1", h.atoms));
  for (int k = 0; k < dim; ++k)
    if (!h.box[k]) in.fail(fmt::format("the header has no '{}lo {}hi' line", "xyz"[k], "xyz"[k]));
  const Mat3 H = lammps_cell_matrix(dim, h.lo, h.hi, h.xy, h.xz, h.yz);
  if (const std::string problem = lammps_cell_problem(dim, H); !problem.empty()) in.fail(problem);
  DataFrame out;
  DumpFrame& frame = out.frame;
  frame.cell = Cell(dim, H);
  const Vec3 origin(h.lo[0], h.lo[1], dim == 3 ? h.lo[2] : 0.0);
  // An atom line holds at least 7 numbers and separators: a count the file
  // cannot hold is refused before anything is allocated.
  const auto n = static_cast<std::size_t>(h.atoms);
  if (n > in.file_size() / 14)
    in.fail(fmt::format("{} atoms, but the file ({} bytes) cannot hold them (truncated data file?)", n, in.file_size()));
  require_memory(fmt::format("{}: {} atoms", path.string(), n), system_memory(static_cast<double>(n), dim));
  Particles& p = frame.particles;
  p.resize(n);
  std::unordered_map<Index, std::size_t> index;
  std::string section = h.first_section, keyword_line = h.first_section_line;
  bool atoms = false, velocities = false;
  while (!section.empty()) {
    if (section == "Atoms") {
      if (atoms) in.fail("a second Atoms section");
      if (keyword_line.find('#') != std::string::npos && split(keyword_line.substr(keyword_line.find('#') + 1)) !=
                                                            std::vector<std::string>{"sphere"})
        in.fail(fmt::format("'{}': granpack reads atom_style sphere (Atoms # sphere: id type diameter density x y z)",
                            keyword_line));
      atoms = true;
    } else if (section == "Velocities") {
      if (!atoms) in.fail("Velocities before Atoms");
      if (velocities) in.fail("a second Velocities section");
      velocities = true;
    } else if (section != "Masses") {
      in.fail(fmt::format("section '{}': granpack reads Atoms, Velocities and Masses only", section));
    }
    const std::size_t rows = section == "Masses" ? static_cast<std::size_t>(std::max(h.types, 1LL)) : n;
    std::size_t read = 0;
    while (read < rows) {
      const std::string line = in.next(fmt::format("{} line {} of {}", section, read + 1, rows));
      const std::vector<std::string> w = split(line);
      if (w.empty()) continue;
      ++read;
      if (section == "Masses") continue;
      std::vector<double> v;
      for (const auto& word : w) v.push_back(in.real(word, section));
      const double id = v[0];
      if (!(std::abs(id) < 9007199254740992.0) || std::floor(id) != id) in.fail(fmt::format("id {} is not an integer", id));
      if (section == "Atoms") {
        if (w.size() != 7 && w.size() != 10)
          in.fail(fmt::format("expected 'id type diameter density x y z [ix iy iz]', got '{}'", line));
        const std::size_t i = read - 1;
        p.id[i] = static_cast<Index>(id);
        if (!index.emplace(p.id[i], i).second) in.fail(fmt::format("duplicate atom id {}", p.id[i]));
        p.radius[i] = 0.5 * v[2];
        const Vec3 x = Vec3(v[4], v[5], dim == 3 ? v[6] : 0.0) - origin;
        if (const std::string problem = grain_problem(frame.cell, p.radius[i], x); !problem.empty())
          in.fail(fmt::format("atom id {}: {}", p.id[i], problem));
        if (!(v[3] > 0.0)) in.fail(fmt::format("atom id {}: density {} must be > 0", p.id[i], v[3]));
        if (out.density == 0.0) out.density = v[3];
        // One material: the densities agree to the digits a writer keeps
        // (granpack writes mass / volume, which rounds differently per radius).
        if (std::abs(v[3] - out.density) > kDensityTolerance * out.density)
          in.fail(fmt::format("atom id {}: density {} differs from the first atom's {} (granpack's grains share one material)",
                              p.id[i], v[3], out.density));
        p.position[i] = frame.cell.wrap(x);
      } else {
        if (w.size() != 7) in.fail(fmt::format("expected 'id vx vy vz wx wy wz', got '{}'", line));
        const auto at = index.find(static_cast<Index>(id));
        if (at == index.end()) in.fail(fmt::format("velocity of atom id {}, which Atoms does not have", id));
        p.velocity[at->second] = Vec3(v[1], v[2], dim == 3 ? v[3] : 0.0);
        p.omega[at->second] = dim == 3 ? Vec3(v[4], v[5], v[6]) : Vec3(0.0, 0.0, v[6]);
      }
    }
    section.clear();
    while (const std::optional<std::string> line = in.maybe_next()) {
      if (split(*line).empty()) continue;
      section = section_of(*line);
      keyword_line = *line;
      if (section.empty()) in.fail(fmt::format("'{}': expected a section keyword (Atoms, Velocities, Masses)", *line));
      break;
    }
  }
  if (!atoms) in.fail("no Atoms section");
  frame.has_velocities = velocities;
  return out;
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
