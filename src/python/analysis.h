// granpack.analyze: the microstructure of a Packing by the library's
// analysis (workflow/analyze_job.h), as `granpack analyze` reports it.
#pragma once

#include <pybind11/pybind11.h>

namespace granpack::python {

void bind_analysis(pybind11::module_& m);

}  // namespace granpack::python
