#include "workflow/model_system.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/memory_estimate.h"
#include "workflow/option_names.h"
#include "core/random_gas.h"
#include "dynamics/time_step.h"

namespace granpack {

io::Model read_model(const std::string& config_path, const io::ModelOverrides& overrides) {
  io::Model m = io::read_model(config_path.empty() ? io::ConfigReader() : io::ConfigReader::from_file(config_path));
  m.law = io::with_overrides(m.law, overrides);
  if (overrides.time_step_factor) {
    if (!(*overrides.time_step_factor > 0.0 && *overrides.time_step_factor < 1.0))
      throw InputError(fmt::format("{}: must lie in (0, 1)", option_value("time-step-factor", *overrides.time_step_factor)));
    m.dynamics.time_step_factor = *overrides.time_step_factor;
  }
  return m;
}

System make_gas_system(const io::Model& model, std::size_t n, int dim, double phi, std::uint64_t seed, const ContactLaw& law,
                       const Vec3& aspect) {
  require_memory(option_value("N", n), system_memory(static_cast<double>(n), dim, model.dynamics.skin_fraction));
  GasSpec gas;
  gas.n = n;
  gas.dim = dim;
  gas.packing_fraction = phi;
  gas.radii = model.radii(dim);
  gas.non_overlapping = true;
  gas.aspect = aspect;
  Random rng(seed);
  Gas g = random_gas(gas, model.material, rng);
  const double skin = model.dynamics.skin_fraction * g.particles.min_radius();
  return System(g.cell, std::move(g.particles), law, skin);
}

double model_time_step(const io::Model& model, const System& system) {
  return paper_time_step(model.dynamics.time_step_factor, system.particles().min_radius(), model.material);
}

}  // namespace granpack
