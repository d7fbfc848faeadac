// A report (nlohmann::json, the same one the command line writes to
// summary.json) as Python dicts and lists.
#pragma once

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

namespace granpack::python {

inline pybind11::object to_python(const nlohmann::json& j) {
  return pybind11::module_::import("json").attr("loads")(j.dump());
}

}  // namespace granpack::python
