#include "protocol/model_system.h"

#include <fmt/format.h>

#include "core/memory_estimate.h"
#include "core/option_names.h"
#include "core/random_gas.h"
#include "dynamics/time_step.h"

namespace granpack {

System make_gas_system(const io::Model& model, std::size_t n, int dim, double phi, std::uint64_t seed, const ContactLaw& law,
                       const Vec3& aspect) {
  require_memory(option_value("N", n), system_memory(static_cast<double>(n), dim, model.dynamics.skin_fraction));
  GasSpec gas;
  gas.n = n;
  gas.dim = dim;
  gas.packing_fraction = phi;
  gas.radii = model.radii;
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
