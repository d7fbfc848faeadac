#include "workflow/packing_input.h"

#include <fmt/format.h>

#include "core/error.h"
#include "dynamics/integrator.h"
#include "workflow/model_system.h"
#include "workflow/option_names.h"

namespace granpack {

InputPacking read_packing_input(const std::string& path, std::optional<int> dump_dim, const std::string& config_path,
                                const io::ModelOverrides& overrides) {
  if (dump_dim && *dump_dim != 2 && *dump_dim != 3)
    throw InputError(fmt::format("{}: must be 2 or 3 (the dimension of a LAMMPS dump or data file)", option_value("dim", *dump_dim)));
  io::Model model = read_model(config_path, overrides);
  model.config.finish();
  const bool from_state = io::is_hdf5_file(path);
  InputPacking in{io::load_packing(path, {model.material, model.law, model.dynamics.skin_fraction, dump_dim, overrides}),
                  std::move(model)};
  if (!from_state) prime_forces(in.state.system);
  return in;
}

}  // namespace granpack
