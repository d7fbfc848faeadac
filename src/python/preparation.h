// granpack.prepare: a random gas -> a jammed packing, by the library's
// preparation (workflow/prepare_job.h), as `granpack prepare` runs it.
#pragma once

#include <pybind11/pybind11.h>

namespace granpack::python {

void bind_preparation(pybind11::module_& m);

}  // namespace granpack::python
