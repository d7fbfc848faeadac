// The theories on numbers or on a Packing (workflow/theory_job.h), for
// granpack.theory (python/granpack/theory.py, which names the arguments).
#pragma once

#include <pybind11/pybind11.h>

namespace granpack::python {

void bind_theories(pybind11::module_& m);

}  // namespace granpack::python
