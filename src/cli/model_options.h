// Options shared by the commands that build a model: --config FILE (TOML,
// io/model_config.h) and command-line overrides of its most used keys.
// Command-line values win over the file; defaults are glass
// (docs/physics.md "Grains").
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "contact/contact_law.h"
#include "dynamics/system.h"
#include "io/config.h"
#include "io/model_config.h"

namespace granpack::cli {

struct ModelOptions {
  std::string config_path;
  std::optional<double> alpha, friction;
  std::optional<std::string> tangential;  // "on" | "off"
  std::optional<double> time_step_factor;

  void add_to(CLI::App& cmd);
};


using io::Model;

Model build_model(const ModelOptions& options);

// A seeded, non-overlapping random gas of the model's grains (the start of
// every preparation, docs/preparation.md) at packing fraction phi, as a System
// with the given law.
System make_gas_system(const Model& model, std::size_t n, int dim, double phi, std::uint64_t seed, const ContactLaw& law,
                       const Vec3& aspect = Vec3::Ones());
// The model's time step, dt = a R_min (rho/mu)^(1/2) (Appendix D).
double model_time_step(const Model& model, const System& system);

}  // namespace granpack::cli
