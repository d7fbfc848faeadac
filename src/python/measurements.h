// granpack.moduli, granpack.modes and granpack.sound: the library's
// measurements of a Packing, with the reports the command line writes.
#pragma once

#include <pybind11/pybind11.h>

namespace granpack::python {

void bind_measurements(pybind11::module_& m);

}  // namespace granpack::python
