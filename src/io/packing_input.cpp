#include "io/packing_input.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "io/lammps_data.h"
#include "io/lammps_dump.h"

namespace granpack::io {

LoadedState load_packing(const std::filesystem::path& path, const PackingModel& model) {
  if (!std::filesystem::exists(path)) throw InputError(fmt::format("--in {}: no such file", path.string()));
  if (is_hdf5_file(path)) {
    LoadedState state = read_state_file(path);
    state.system.set_law(with_overrides(state.system.law(), model.law_overrides));  // no overrides: the same law
    return state;
  }
  const bool data = is_lammps_data_path(path);
  Material material = model.material;
  DumpFrame frame;
  if (data) {
    DataFrame d = read_lammps_data(path, model.dump_dim);
    frame = std::move(d.frame);
    material.density = d.density;
  } else {
    frame = read_lammps_dump(path, model.dump_dim);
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
