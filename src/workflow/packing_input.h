// The packing a command (forces, convert, bench) or granpack.read takes as
// input: a state file, or a LAMMPS dump or data file (io/packing_input.h),
// whose grains get the model of a TOML file (empty: glass, docs/physics.md
// "Grains") with the command line's or the arguments' overrides, and, as
// such files carry no forces, their static forces with an empty history. A
// state file keeps its own forces and law (the overrides change the law).
#pragma once

#include <optional>
#include <string>

#include "io/packing_input.h"
#include "io/state_file.h"

namespace granpack {

struct InputPacking {
  io::LoadedState state;
  io::Model model;  // of the configuration, with the overrides (finished: unknown keys refused)
};

// `dump_dim`: the dimension of a dump or data file; unset: the file's own
// (io/packing_input.h dump_dimension). A state file knows its own.
InputPacking read_packing_input(const std::string& path, std::optional<int> dump_dim, const std::string& config_path,
                                const io::ModelOverrides& overrides);

}  // namespace granpack
