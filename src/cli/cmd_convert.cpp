// granpack convert: packing.h5 <-> LAMMPS dump, and to LAMMPS data / VTK.
// The output format follows the extension of --out. A dump read into a
// state file gets the model's material and law (--config and flags), zero
// tangential history, and its static forces, so the state is consistent.
#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/input_options.h"
#include "core/error.h"
#include "io/packing_output.h"

namespace granpack::cli {

namespace {

struct ConvertOptions {
  PackingInputOptions input;
  std::string out;
};

void run_convert(const ConvertOptions& o) {
  const InputPacking in = o.input.read();
  const System& system = in.state.system;
  io::write_packing(o.out, system, in.state.record, "--out");
  fmt::print("convert: {} grains, {} -> {}\n", system.size(), o.input.in, o.out);
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto options = std::make_shared<ConvertOptions>();
  auto* cmd = app.add_subcommand("convert", "Convert packing.h5 <-> LAMMPS dump; also to LAMMPS data (.data) and VTK (.vtk)");
  options->input.add_to(*cmd, "2 or 3: the dimension of a LAMMPS dump or data file (default: the file's own: 2D where every grain has z = 0)");
  cmd->add_option("--out", options->out, "output file; format from extension: .h5 .dump .lammpstrj .data .vtk")->required();
  cmd->callback([options] { run_convert(*options); });
}

}  // namespace granpack::cli
