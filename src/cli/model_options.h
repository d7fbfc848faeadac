// Options shared by the commands that build a model: --config FILE (TOML,
// io/model_config.h) and command-line overrides of its most used keys.
// Command-line values win over the file; defaults are glass
// (docs/physics.md "Grains").
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "workflow/model_system.h"

namespace granpack::cli {

struct ModelOptions {
  std::string config_path;
  std::optional<double> alpha, friction;
  std::optional<std::string> tangential;  // "on" | "off"
  std::optional<double> time_step_factor;

  void add_to(CLI::App& cmd);
  io::ModelOverrides overrides() const;
};

using io::Model;

Model build_model(const ModelOptions& options);

}  // namespace granpack::cli
