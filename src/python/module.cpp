// The compiled part of the Python package granpack (python/granpack,
// docs/python.md). Errors: bad input raises ValueError naming the argument
// (a file that is not there FileNotFoundError, an argument of the wrong type
// TypeError); a packing that is not at equilibrium, or a run that does not
// converge, raises granpack.ConvergenceError with the diagnosis.
#include <pybind11/pybind11.h>

#include "core/error.h"
#include "workflow/option_names.h"
#include "workflow/thread_options.h"
#include "python/analysis.h"
#include "python/measurements.h"
#include "python/packing.h"
#include "python/preparation.h"
#include "python/theories.h"

namespace py = pybind11;

PYBIND11_MODULE(_granpack, m) {
  m.doc() = "granpack: DEM packings, their elasticity and sound (compiled core; import granpack)";
  m.attr("__version__") = GRANPACK_VERSION;
  static py::exception<granpack::PhysicsError> convergence(m, "ConvergenceError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr e) {
    try {
      if (e) std::rethrow_exception(e);
    } catch (const granpack::NotAtEquilibrium& x) {
      PyErr_SetString(convergence.ptr(), x.what());
    } catch (const granpack::PhysicsError& x) {
      PyErr_SetString(convergence.ptr(), x.what());
    } catch (const granpack::MissingFile& x) {
      PyErr_SetString(PyExc_FileNotFoundError, x.what());
    } catch (const granpack::InputError& x) {
      PyErr_SetString(PyExc_ValueError, x.what());
    }
  });
  granpack::python::bind_packing(m);
  granpack::python::bind_measurements(m);
  granpack::python::bind_preparation(m);
  granpack::python::bind_analysis(m);
  granpack::python::bind_theories(m);
  // The library's checks name the Python argument (max_steps = 0), not the option (--max-steps 0).
  granpack::set_option_spelling(granpack::OptionSpelling::Python);
  // As on the command line: a fixed count where OMP_NUM_THREADS is set, else auto.
  granpack::apply_thread_policy(granpack::default_thread_policy());
  m.def(
      "set_threads",
      [](const py::object& threads) {
        granpack::apply_thread_policy(granpack::parse_thread_policy(py::str(threads), "threads ="));
      },
      py::arg("threads"),
      "Threads of the step loops: 'auto' (the default: up to the cores, the count measured fastest; "
      "docs/performance.md \"Threads under load\") or a count from 1 to the cores. Results do not depend on it.");
}
