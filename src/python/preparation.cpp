#include "python/preparation.h"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <optional>

#include "core/error.h"
#include "workflow/blow_up_limits.h"
#include "workflow/model_system.h"
#include "workflow/prepare_job.h"
#include "python/columns.h"
#include "python/convergence.h"
#include "python/arguments.h"
#include "python/json_to_python.h"
#include "python/packing.h"

namespace granpack::python {

namespace py = pybind11;

namespace {

py::dict trajectory_arrays(const std::vector<TrajectoryPoint>& points) {
  py::list stage;
  for (const TrajectoryPoint& t : points) stage.append(t.stage);
  py::dict out;
  out["step"] = column(points, &TrajectoryPoint::step);
  out["stage"] = stage;
  out["p"] = column(points, &TrajectoryPoint::pressure);
  out["phi"] = column(points, &TrajectoryPoint::phi);
  out["Z"] = column(points, &TrajectoryPoint::Z);
  out["Z_nonrattler"] = column(points, &TrajectoryPoint::Z_nonrattler);
  out["unbalanced_force_ratio"] = column(points, &TrajectoryPoint::unbalanced_force_ratio);
  return out;
}

py::dict prepare(const py::object& n, const std::optional<double>& p, int dim, bool friction, const std::string& protocol, const std::string& relaxer,
                 const std::string& cell, std::uint64_t seed, const py::object& aspect, double initial_phi,
                 double compression_rate, double pressure_tolerance, double force_tolerance, std::uint64_t max_steps,
                 double time_step, double max_time, double max_overlap, const std::optional<std::string>& config,
                 const std::optional<double>& alpha, const std::optional<double>& friction_coefficient,
                 const py::object& progress) {
  PrepareRequest request;
  request.N = whole_number_argument(n, "N");
  request.p = p;
  request.dim = dim;
  request.friction = friction ? "on" : "off";
  request.protocol = protocol;
  request.relaxer = relaxer;
  request.cell = cell;
  request.seed = seed;
  request.aspect = number_list_argument(aspect, "aspect");
  request.initial_phi = initial_phi;
  request.compression_rate = compression_rate;
  request.pressure_tolerance = pressure_tolerance;
  request.force_tolerance = force_tolerance;
  request.max_steps = max_steps;
  request.time_step = time_step;
  request.max_time = max_time;
  const BlowUpLimits limits = blow_up_limits(max_overlap);
  io::ModelOverrides overrides;
  overrides.alpha = alpha;
  overrides.friction = friction_coefficient;
  io::Model model = read_model(config.value_or(""), overrides);
  model.config.finish();
  PreparationPlan plan = plan_preparation(request, model, limits);
  PreparationResult result;
  nlohmann::json summary;
  {
    const py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    // Ctrl-C is seen at each report (every few hundred steps) and stops the run.
    result = run_preparation(plan.system, plan.request, plan.settings, plan.record, limits,
                             [&](const nlohmann::json& record, const std::string&) {
                               const py::gil_scoped_acquire gil;
                               if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                               if (!progress.is_none()) progress(to_python(record));
                             })
                 .result;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    plan.record.protocol = protocol_record(plan.request, result.converged);
    summary = preparation_summary(plan.system, plan.request, plan.settings, result, wall, false);
  }
  py::dict out = to_python(summary);
  out["trajectory"] = trajectory_arrays(result.trajectory);
  out["packing"] = Packing{io::LoadedState{std::move(plan.system), std::move(plan.record)}, "granpack.prepare"};
  if (!result.converged) raise_not_converged(result.diagnosis, out);
  return out;
}

}  // namespace

void bind_preparation(py::module_& m) {
  const PrepareRequest d;  // the command's defaults
  m.def("prepare", &prepare, py::arg("N") = d.N, py::arg("p") = py::none(), py::arg("dim") = d.dim, py::arg("friction") = false,
        py::arg("protocol") = d.protocol, py::arg("relaxer") = d.relaxer, py::arg("cell") = d.cell, py::arg("seed") = d.seed,
        py::arg("aspect") = d.aspect, py::arg("initial_phi") = d.initial_phi, py::arg("compression_rate") = d.compression_rate,
        py::arg("pressure_tolerance") = d.pressure_tolerance, py::arg("force_tolerance") = d.force_tolerance,
        py::arg("max_steps") = d.max_steps, py::arg("time_step") = d.time_step, py::arg("max_time") = d.max_time,
        py::arg("max_overlap") = BlowUpLimits{}.max_overlap_ratio, py::arg("config") = py::none(), py::arg("alpha") = py::none(),
        py::arg("friction_coefficient") = py::none(), py::arg("progress") = py::none(),
        "A jammed packing of N grains at the target pressure p [Pa] (2D: N/m; default 1e5 Pa, in 2D 20 N/m), from a "
        "seeded random gas, as `granpack prepare` makes it (docs/preparation.md): the same arguments (0 means the "
        "command's default), the same checks, blow-up detection (max_overlap), wall-time budget (max_time [s], 0: "
        "none), equilibrium verdict and bits. Returns a dict: the summary's fields (p, phi, Z, Z_nonrattler, the "
        "verdict under 'equilibrium', steps, wall_s, ...), 'packing' (a granpack.Packing) and 'trajectory' (numpy "
        "arrays step, p, phi, Z, Z_nonrattler, unbalanced_force_ratio, and the list stage). friction=True: tangential "
        "springs and Coulomb friction (friction_coefficient, default the config's 0.3) from the gas. config: a TOML "
        "model file (default glass). progress(record) is called with each log record (a dict) as it runs; Ctrl-C "
        "stops it. Raises ConvergenceError when no equilibrium is reached; its `result` attribute holds this dict "
        "for the last state.");
}

}  // namespace granpack::python
