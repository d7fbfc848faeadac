#include "cli/model_options.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/memory_estimate.h"
#include "core/random_gas.h"
#include "dynamics/time_step.h"

namespace granpack::cli {

void ModelOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--config", config_path, "TOML file with [material], [contact], [grains], [dynamics] (see README)");
  cmd.add_option("--alpha", alpha, "tangential stiffness scale alpha in [0, 1] (Eq. (38))");
  cmd.add_option("--friction-coefficient", friction, "Coulomb coefficient mu_f >= 0");
  cmd.add_option("--tangential", tangential, "tangential forces: on (Mindlin) or off (frictionless)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("--time-step-factor", time_step_factor, "a in dt = a R_min (rho/mu)^(1/2), in (0, 1)");
}

Model build_model(const ModelOptions& options) {
  Model m = io::read_model(options.config_path.empty() ? io::ConfigReader() : io::ConfigReader::from_file(options.config_path));
  if (options.alpha) m.law.alpha = *options.alpha;
  if (options.friction) m.law.friction = *options.friction;
  if (options.tangential) m.law.tangential = *options.tangential == "on" ? TangentialLaw::Mindlin : TangentialLaw::None;
  if (options.time_step_factor) {
    if (!(*options.time_step_factor > 0.0 && *options.time_step_factor < 1.0))
      throw InputError(fmt::format("--time-step-factor = {}: must lie in (0, 1)", *options.time_step_factor));
    m.dynamics.time_step_factor = *options.time_step_factor;
  }
  m.law.validate();
  return m;
}

}  // namespace granpack::cli

namespace granpack::cli {

System make_gas_system(const Model& model, std::size_t n, int dim, double phi, std::uint64_t seed, const ContactLaw& law,
                       const Vec3& aspect) {
  require_memory(fmt::format("--N {}", n), system_memory(static_cast<double>(n), dim, model.dynamics.skin_fraction));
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

double model_time_step(const Model& model, const System& system) {
  return paper_time_step(model.dynamics.time_step_factor, system.particles().min_radius(), model.material);
}

}  // namespace granpack::cli
