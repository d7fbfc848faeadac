#include "python/arguments.h"

#include <cmath>

namespace granpack::python {

namespace py = pybind11;

namespace {

bool is_text(const py::handle& v) { return py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v); }

// A number: has __float__ and is not a string or a sized container (an
// ndarray has __float__ too, and raises for more than one item).
bool is_number(const py::handle& v) { return !is_text(v) && py::hasattr(v, "__float__") && !py::hasattr(v, "__len__"); }

[[noreturn]] void refuse(const py::handle& value, const std::string& name, const char* expected) {
  throw py::type_error(name + " = " + std::string(py::repr(value)) + ": expected " + expected);
}

}  // namespace

double number_argument(const py::handle& value, const std::string& name) {
  if (!is_number(value)) refuse(value, name, "a number");
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
}

long long whole_number_argument(const py::handle& value, const std::string& name) {
  constexpr const char* expected = "a whole number (such as 1000 or 1e4)";
  if (!is_number(value)) refuse(value, name, expected);
  const double x = number_argument(value, name);
  if (!std::isfinite(x) || x != std::floor(x) || std::abs(x) > 9.0e15) refuse(value, name, expected);
  return static_cast<long long>(x);
}

std::vector<double> number_list_argument(const py::handle& value, const std::string& name) {
  constexpr const char* expected = "a number or a sequence of numbers";
  if (is_number(value)) return {number_argument(value, name)};
  if (is_text(value) || !py::hasattr(value, "__len__") || !py::hasattr(value, "__iter__")) refuse(value, name, expected);
  std::vector<double> out;
  for (const py::handle item : value) {
    if (!is_number(item)) refuse(value, name, expected);
    out.push_back(number_argument(item, name));
  }
  return out;
}

py::object packing_argument(const py::handle& value) {
  if (py::isinstance<Packing>(value)) return py::reinterpret_borrow<py::object>(value);
  if (py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"))
    return py::cast(read_packing(py::str(py::module_::import("os").attr("fspath")(value)), std::nullopt, std::nullopt));
  refuse(value, "packing", "a granpack.Packing or the path of a packing file");
}

}  // namespace granpack::python
