// granpack.ConvergenceError raised with what the call would have returned
// for its last state, as the error's attribute `result` (docs/python.md
// "Errors"): a long run that did not converge is not lost.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

namespace granpack::python {

[[noreturn]] inline void raise_not_converged(const std::string& message, const pybind11::dict& result) {
  const pybind11::object type = pybind11::module_::import("granpack._granpack").attr("ConvergenceError");
  pybind11::object error = type(message);
  error.attr("result") = result;
  PyErr_SetObject(type.ptr(), error.ptr());
  throw pybind11::error_already_set();
}

}  // namespace granpack::python
