#include "python/json_to_python.h"

#include <array>
#include <string_view>

namespace granpack::python {

namespace py = pybind11;

namespace {

bool is_tensor_key(const py::handle& key) {
  static constexpr std::array<std::string_view, 6> tensors{"stress", "tensor", "B", "C", "B_affine", "C_affine"};
  if (!py::isinstance<py::str>(key)) return false;
  const std::string k = py::str(key);
  for (const std::string_view t : tensors)
    if (k == t) return true;
  return false;
}

void tensors_as_arrays(const py::handle& value, const py::object& as_array) {
  if (py::isinstance<py::dict>(value)) {
    py::dict d = py::reinterpret_borrow<py::dict>(value);
    for (const auto& [key, item] : d) {
      if (is_tensor_key(key) && py::isinstance<py::list>(item))
        d[key] = as_array(item, "float64");
      else
        tensors_as_arrays(item, as_array);
    }
  } else if (py::isinstance<py::list>(value)) {
    for (const py::handle item : py::reinterpret_borrow<py::list>(value)) tensors_as_arrays(item, as_array);
  }
}

}  // namespace

py::object to_python(const nlohmann::json& j) {
  py::object out = py::module_::import("json").attr("loads")(j.dump());
  tensors_as_arrays(out, py::module_::import("numpy").attr("array"));
  return out;
}

}  // namespace granpack::python
