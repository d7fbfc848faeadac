// The model a run simulates, read from a configuration (TOML keys below; SI
// units) with the defaults of docs/physics.md "Grains" and "The contact law".
// The command line overrides what it names.
//   [material]  shear_modulus [Pa], poisson, density [kg/m^3]
//   [contact]   normal = "hertz"|"power", normal_coefficient [N/m^b], normal_exponent,
//               tangential = "mindlin"|"none", alpha, friction,
//               beta_n, beta_t [N s/m], brilliantov_A [s]
//   [grains]    distribution = "bidisperse"|"monodisperse"|"uniform"|"lognormal",
//               r1, r2 [m], fraction_r1, lognormal_sigma
//   [dynamics]  time_step_factor (a of Appendix D), skin_fraction (of R_min),
//               damping [1/s], rotational_damping [1/s]
#pragma once

#include <optional>
#include <string>

#include "contact/contact_law.h"
#include "core/material.h"
#include "core/size_distribution.h"
#include "io/config.h"

namespace granpack::io {

struct DynamicsSettings {
  double time_step_factor = 0.1;
  double skin_fraction = 0.1;
  double damping = 0.0;             // gamma; 0: the protocol chooses
  double rotational_damping = 0.0;  // gamma_r
};

Material read_material(ConfigReader& config);
ContactLaw read_contact_law(ConfigReader& config, const Material& material);
// The [grains] keys over the defaults `d` (SizeDistribution::default_for).
SizeDistribution read_size_distribution(ConfigReader& config, SizeDistribution d);
DynamicsSettings read_dynamics(ConfigReader& config);

// Everything a configuration describes. finish() (unknown keys) is left to
// the caller, which may read its own keys too.
struct Model {
  ConfigReader config;
  Material material;
  ContactLaw law;
  SizeDistribution radii_3d, radii_2d;  // the [grains] keys over each dimension's default
  const SizeDistribution& radii(int dim) const { return dim == 2 ? radii_2d : radii_3d; }
  DynamicsSettings dynamics;
};

// The model of `config` (defaults: glass, docs/physics.md "Grains");
// range errors name the key and the file.
Model read_model(ConfigReader config);

// What a command names over its configuration (the command line's
// --alpha, --friction-coefficient, --tangential, --time-step-factor; the
// Python functions' arguments of the same names). Values win over the file.
struct ModelOverrides {
  std::optional<double> alpha, friction;
  std::optional<bool> tangential;  // Mindlin (true) or frictionless (false)
  std::optional<double> time_step_factor;
};

// `law` with the overrides of the command line applied (alpha, mu_f, the
// tangential part) and validated (InputError naming the option).
ContactLaw with_overrides(ContactLaw law, const ModelOverrides& overrides);

}  // namespace granpack::io
