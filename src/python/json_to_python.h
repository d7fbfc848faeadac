// A report (nlohmann::json, the same one the command line writes to
// summary.json) as Python dicts and lists, with its tensors as numpy arrays.
#pragma once

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace granpack::python {

// The report as Python objects; the values of the tensor keys (stress, the
// fabric tensor, and the moduli's Voigt matrices B, C, B_affine, C_affine), wherever they sit,
// become float ndarrays (null entries NaN).
pybind11::object to_python(const nlohmann::json& j);

}  // namespace granpack::python
