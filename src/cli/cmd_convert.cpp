// granpack convert: packing.h5 <-> LAMMPS dump, and to LAMMPS data / VTK.
// The output format follows the extension of --out. A dump read into a
// state file gets the model's material and law (--config and flags), zero
// tangential history, and its static forces, so the state is consistent.
#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/model_options.h"
#include "core/error.h"
#include "dynamics/integrator.h"
#include "io/lammps_data.h"
#include "io/lammps_dump.h"
#include "io/packing_input.h"

namespace granpack::cli {

namespace {

struct ConvertOptions {
  std::string in, out;
  int dim = 3;
  ModelOptions model;
};

enum class Format { State, Dump, Data, Vtk };

Format format_of(const std::filesystem::path& out) {
  const std::string ext = out.extension().string();
  if (ext == ".h5") return Format::State;
  if (ext == ".dump" || ext == ".lammpstrj") return Format::Dump;
  if (ext == ".data") return Format::Data;
  if (ext == ".vtk") return Format::Vtk;
  throw InputError(fmt::format("--out {}: unknown extension '{}'; allowed .h5 (granpack state), .dump or .lammpstrj "
                               "(LAMMPS dump), .data (LAMMPS data file), .vtk (ParaView points)",
                               out.string(), ext));
}

void run_convert(const ConvertOptions& o) {
  const Format format = format_of(o.out);
  const Model model = build_model(o.model);
  model.config.finish();
  const bool from_state = io::is_hdf5_file(o.in);
  io::LoadedState state = io::load_packing(o.in, {model.material, model.law, model.dynamics.skin_fraction, o.dim});
  System& system = state.system;
  if (!from_state) prime_forces(system);
  const std::filesystem::path parent = std::filesystem::path(o.out).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(fmt::format("--out {}: directory {} does not exist", o.out, parent.string()));
  switch (format) {
    case Format::State: io::write_state_file(o.out, system, state.record); break;
    case Format::Dump: io::write_lammps_dump(o.out, system.cell(), system.particles(), static_cast<std::int64_t>(system.step)); break;
    case Format::Data: io::write_lammps_data(o.out, system.cell(), system.particles()); break;
    case Format::Vtk: io::write_vtk_points(o.out, system.cell(), system.particles()); break;
  }
  fmt::print("convert: {} grains, {} -> {}\n", system.size(), o.in, o.out);
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto options = std::make_shared<ConvertOptions>();
  auto* cmd = app.add_subcommand("convert", "Convert packing.h5 <-> LAMMPS dump; also to LAMMPS data (.data) and VTK (.vtk)");
  cmd->add_option("--in", options->in, "packing.h5 or LAMMPS text dump")->required();
  cmd->add_option("--out", options->out, "output file; format from extension: .h5 .dump .lammpstrj .data .vtk")->required();
  cmd->add_option("--dim", options->dim, "2 or 3: dimension of a LAMMPS dump")->check(CLI::IsMember({2, 3}));
  options->model.add_to(*cmd);
  cmd->callback([options] { run_convert(*options); });
}

}  // namespace granpack::cli
