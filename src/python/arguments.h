// Arguments as a Python user writes them: a number or any sequence of
// numbers (list, tuple, ndarray) where the command line takes a list, a
// path where a Packing is expected; anything else raises TypeError naming
// the argument, what it was given and what it takes.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "python/packing.h"

namespace granpack::python {

// A real number (int, float, numpy scalar; not a string).
double number_argument(const pybind11::handle& value, const std::string& name);
// A whole number: an int, a numpy integer, or a float with no fractional
// part (N=1e4, as --N 1e4 on the command line).
long long whole_number_argument(const pybind11::handle& value, const std::string& name);
// A number (one item) or a sequence of numbers.
std::vector<double> number_list_argument(const pybind11::handle& value, const std::string& name);
// value.cast<T>(), or TypeError saying that `name` takes `expected`.
template <class T>
T cast_argument(const pybind11::handle& value, const std::string& name, const char* expected) {
  try {
    return value.cast<T>();
  } catch (const pybind11::cast_error&) {
    throw pybind11::type_error(name + " = " + std::string(pybind11::repr(value)) + ": expected " + expected);
  }
}
// A granpack.Packing (as given), or the path (str or os.PathLike) of a
// packing file, read as granpack.read reads it.
pybind11::object packing_argument(const pybind11::handle& value);

}  // namespace granpack::python
