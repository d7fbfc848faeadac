#include "cli/input_options.h"

namespace granpack::cli {

void PackingInputOptions::add_to(CLI::App& cmd, const std::string& dim_help) {
  cmd.add_option("--in", in, "packing.h5 or LAMMPS text dump")->required();
  cmd.add_option("--dim", dim, dim_help)->check(CLI::IsMember({2, 3}));
  model.add_to(cmd);
}

InputPacking PackingInputOptions::read() const { return read_packing_input(in, dim, model.config_path, model.overrides()); }

}  // namespace granpack::cli
