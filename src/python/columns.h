// Tables of the library (a vector of row structs) as numpy columns: one
// array per field, copied.
#pragma once

#include <pybind11/numpy.h>

#include <vector>

#include "core/types.h"

namespace granpack::python {

// Field `field` of every row, as a 1-d array of Out.
template <class Out, class Row, class T>
pybind11::array_t<Out> column_as(const std::vector<Row>& rows, T Row::*field) {
  pybind11::array_t<Out> a(static_cast<pybind11::ssize_t>(rows.size()));
  auto v = a.template mutable_unchecked<1>();
  for (std::size_t k = 0; k < rows.size(); ++k) v(static_cast<pybind11::ssize_t>(k)) = static_cast<Out>(rows[k].*field);
  return a;
}

// ... of the field's own type.
template <class Row, class T>
pybind11::array_t<T> column(const std::vector<Row>& rows, T Row::*field) {
  return column_as<T>(rows, field);
}

// A vector field of every row, as an (n, dim) array.
template <class Row>
pybind11::array_t<double> vector_column(const std::vector<Row>& rows, Vec3 Row::*field, int dim) {
  pybind11::array_t<double> a({static_cast<pybind11::ssize_t>(rows.size()), static_cast<pybind11::ssize_t>(dim)});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (int c = 0; c < dim; ++c) v(static_cast<pybind11::ssize_t>(k), c) = (rows[k].*field)[c];
  return a;
}

}  // namespace granpack::python
