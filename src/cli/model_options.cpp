#include "cli/model_options.h"

namespace granpack::cli {

void ModelOptions::add_to(CLI::App& cmd) {
  cmd.add_option("--config", config_path, "TOML file with [material], [contact], [grains], [dynamics] (docs/cli.md \"Configuration files\")");
  cmd.add_option("--alpha", alpha, "tangential stiffness scale alpha in [0, 1] (Eq. (38))");
  cmd.add_option("--friction-coefficient", friction, "Coulomb coefficient mu_f >= 0");
  cmd.add_option("--tangential", tangential, "tangential forces: on (Mindlin) or off (frictionless)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd.add_option("--time-step-factor", time_step_factor, "a in dt = a R_min (rho/mu)^(1/2), in (0, 1)");
}

io::ModelOverrides ModelOptions::overrides() const {
  io::ModelOverrides o;
  o.alpha = alpha;
  o.friction = friction;
  if (tangential) o.tangential = *tangential == "on";
  o.time_step_factor = time_step_factor;
  return o;
}

Model build_model(const ModelOptions& options) { return read_model(options.config_path, options.overrides()); }

}  // namespace granpack::cli
