// granpack.Packing: a packing held by the Python module (python/granpack),
// read from packing.h5 or a LAMMPS dump. The module's functions never change
// it (they work on copies), so the numpy views it hands out stay valid and
// are read-only.
#pragma once

#include <pybind11/pybind11.h>

#include <optional>
#include <string>

#include "io/state_file.h"

namespace granpack::python {

struct Packing {
  io::LoadedState state;
  std::string source;  // the file it was read from (named in messages)
};

// granpack.read: a packing file of any format (workflow/packing_input.h).
Packing read_packing(const std::string& path, const std::optional<int>& dim, const std::optional<std::string>& config);

void bind_packing(pybind11::module_& m);

}  // namespace granpack::python
