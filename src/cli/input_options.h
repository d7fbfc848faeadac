// --in, --dim and the model options of a command that reads a packing in any
// format (packing.h5, LAMMPS dump or data file; workflow/packing_input.h).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "cli/model_options.h"
#include "workflow/packing_input.h"

namespace granpack::cli {

struct PackingInputOptions {
  std::string in;
  std::optional<int> dim;  // of a dump or data file; unset: the file's own
  ModelOptions model;

  void add_to(CLI::App& cmd, const std::string& dim_help);
  InputPacking read() const;
};

}  // namespace granpack::cli
