#include "io/packing_input.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/lammps_data.h"
#include "io/lammps_dump.h"
#include "io/packing_checks.h"

namespace granpack::io {

namespace {

// Whether every grain of a dump (its ITEM: ATOMS section, column z) or of a
// data file (its Atoms section, atom_style sphere: id type diameter density
// x y z) has z = 0; false also where the file cannot be read so far (its
// reader then says what is wrong).
bool every_grain_in_the_plane(const std::filesystem::path& path, bool data) {
  std::ifstream in(path);
  std::string line;
  std::size_t z_column = 6, grains = 0;
  bool in_atoms = false;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<std::string> f{std::istream_iterator<std::string>(fields), std::istream_iterator<std::string>()};
    if (data) {
      if (!f.empty() && f[0] == "Atoms") { in_atoms = true; continue; }
      if (in_atoms && !f.empty() && (f[0] == "Velocities" || f[0] == "Masses")) break;
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      in_atoms = true;
      const auto z = std::find(f.begin(), f.end(), "z");
      if (z == f.end()) return false;
      z_column = static_cast<std::size_t>(z - f.begin()) - 2;  // after "ITEM:" and "ATOMS"
      continue;
    } else if (line.rfind("ITEM:", 0) == 0) {
      if (in_atoms) break;  // the next frame
      continue;
    }
    if (!in_atoms || f.empty()) continue;
    if (f.size() <= z_column) return false;
    char* end = nullptr;
    const double z = std::strtod(f[z_column].c_str(), &end);
    if (*end != '\0' || z != 0.0) return false;
    ++grains;
  }
  return grains > 0;
}

}  // namespace

int dump_dimension(const std::filesystem::path& path, bool data) {
  if (data) {
    std::ifstream in(path);
    std::string title;
    std::getline(in, title);
    if (title.rfind("granpack packing", 0) == 0) {
      if (title.find(", 2D)") != std::string::npos) return 2;
      if (title.find(", 3D)") != std::string::npos) return 3;
    }
  }
  return every_grain_in_the_plane(path, data) ? 2 : 3;
}

LoadedState load_packing(const std::filesystem::path& path, const PackingModel& model) {
  require_packing_file(path);
  if (is_hdf5_file(path)) {
    LoadedState state = read_state_file(path);
    state.system.set_law(with_overrides(state.system.law(), model.law_overrides));  // no overrides: the same law
    return state;
  }
  const bool data = is_lammps_data_path(path);
  const int dim = model.dump_dim ? *model.dump_dim : dump_dimension(path, data);
  Material material = model.material;
  DumpFrame frame;
  if (data) {
    DataFrame d = read_lammps_data(path, dim);
    frame = std::move(d.frame);
    material.density = d.density;
  } else {
    frame = read_lammps_dump(path, dim);
  }
  frame.particles.assign_mass(material);
  const double skin = model.skin_fraction * frame.particles.min_radius();
  RunRecord record;
  record.material = material;
  record.protocol = nlohmann::json{{"source", data ? "LAMMPS data file" : "LAMMPS dump"}, {"file", path.string()},
                                   {"timestep", frame.timestep}}
                        .dump();
  try {  // the System's own checks (e.g. a cell too small for the grains) name the file too
    return LoadedState{System(frame.cell, std::move(frame.particles), model.law, skin), record};
  } catch (const InputError& e) {
    throw InputError(in_file(path.string(), e.what()));
  }
}

}  // namespace granpack::io
