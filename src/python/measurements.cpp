#include "python/measurements.h"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <optional>

#include "core/error.h"
#include "protocol/modes_report.h"
#include "protocol/moduli_report.h"
#include "protocol/sound_report.h"
#include "python/json_to_python.h"
#include "python/packing.h"

namespace granpack::python {

namespace py = pybind11;

namespace {

py::array_t<double> to_numpy(const Eigen::MatrixXd& M) {
  py::array_t<double> a({M.rows(), M.cols()});
  auto v = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) v(i, j) = M(i, j);
  return a;
}

py::array_t<double> to_numpy(const Eigen::VectorXd& x) {
  py::array_t<double> a(x.size());
  std::copy(x.data(), x.data() + x.size(), a.mutable_data());
  return a;
}

py::array_t<double> to_numpy(const std::vector<double>& x) {
  py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
  std::copy(x.begin(), x.end(), a.mutable_data());
  return a;
}

// A progress callback for the library: calls `progress(what, fraction)`
// with the GIL held and stops the run (the Python exception propagates) on
// Ctrl-C.
std::function<void(const std::string&, double)> python_progress(const py::object& progress) {
  return [progress](const std::string& what, double fraction) {
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none()) progress(what, fraction);
  };
}

py::dict moduli(const Packing& p, const std::vector<double>& alphas, const std::string& method, bool force, bool polish,
                double max_unbalanced) {
  if (method != "linear")
    throw InputError(fmt::format("method = '{}': granpack.moduli computes the exact linear response ('linear'); the strain "
                                 "steps run with `granpack moduli --method dynamic`",
                                 method));
  if (alphas.empty()) throw InputError("alpha = []: give at least one tangential stiffness scale in [0, 1]");
  for (double a : alphas)
    if (!(a >= 0.0 && a <= 1.0)) throw InputError(fmt::format("alpha = {}: must lie in [0, 1]", a));
  if (!(max_unbalanced > 0.0)) throw InputError(fmt::format("max_unbalanced = {}: must be > 0", max_unbalanced));
  System packing = p.state.system;  // the polish moves grains: the Packing stays as read
  nlohmann::json summary, linear = nlohmann::json::object();
  std::vector<LinearResponse> responses;
  {
    const py::gil_scoped_release release;
    ModuliStartSettings s;
    s.max_unbalanced = max_unbalanced;
    s.force = force;
    s.no_polish = !polish;
    s.no_polish_name = "polish=False";
    const ModuliStart start = start_moduli(packing, p.state.record, p.source, s);
    for (double alpha : alphas) {
      const auto t0 = std::chrono::steady_clock::now();
      responses.push_back(linear_response(packing, {alpha}));
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      linear[fmt::format("{}", alpha)] = linear_json(responses.back(), start.phi, start.grain_density, wall);
    }
    summary = moduli_summary_head(packing, start, p.source, method, alphas);
    summary["linear"] = linear;
    if (const std::optional<std::string> failure = polish_failure(start)) throw PhysicsError(*failure);
  }
  py::dict out = to_python(summary);
  // The tensors as numpy arrays beside their JSON rows.
  for (std::size_t k = 0; k < alphas.size(); ++k) {
    py::dict entry = out["linear"][py::str(fmt::format("{}", alphas[k]))];
    entry["B"] = to_numpy(responses[k].B);
    entry["C"] = to_numpy(responses[k].C);
    entry["B_affine"] = to_numpy(responses[k].B_affine);
    entry["C_affine"] = to_numpy(responses[k].C_affine);
  }
  return out;
}

ModesMethod modes_method(const std::string& name) {
  if (name == "dense") return ModesMethod::dense;
  if (name == "lanczos") return ModesMethod::lanczos;
  if (name == "automatic") return ModesMethod::automatic;
  throw InputError(fmt::format("method = '{}': must be 'automatic', 'dense' or 'lanczos'", name));
}

py::dict modes(const Packing& p, const std::optional<double>& alpha, const std::string& method, int count, int bins, bool force) {
  if (alpha && !(*alpha >= 0.0 && *alpha <= 1.0)) throw InputError(fmt::format("alpha = {}: must lie in [0, 1]", *alpha));
  if (count < 1) throw InputError(fmt::format("count = {}: must be >= 1", count));
  if (bins < 1) throw InputError(fmt::format("bins = {}: must be >= 1", bins));
  ModesOptions mo;
  mo.alpha = alpha;
  mo.method = modes_method(method);
  mo.count = count;
  System packing = p.state.system;
  nlohmann::json summary;
  ModesReport report;
  {
    const py::gil_scoped_release release;
    const JudgedPacking judged = judge_packing(packing, p.state.record, p.source, {}, force,
                                               "its modes would be those of a state that moves");
    report = modes_report(packing, mo, bins);
    summary = judged_packing_json(p.source, judged);
    summary.update(modes_json(report));
  }
  py::dict out = to_python(summary);
  out["omega2"] = to_numpy(report.modes.eigenvalues);
  out["participation"] = to_numpy(report.modes.participation);
  Eigen::MatrixXd dos(static_cast<Eigen::Index>(report.dos.size()), 4);
  for (std::size_t k = 0; k < report.dos.size(); ++k) {
    const DosBin& b = report.dos[k];
    dos.row(static_cast<Eigen::Index>(k)) << b.omega_low, b.omega_high, b.density, debye_density_per_dof(report, b).value_or(NAN);
  }
  out["dos"] = to_numpy(dos);
  if (!report.modes.converged) throw PhysicsError(fmt::format("modes: {}", report.modes.message));
  return out;
}

std::vector<Polarisation> polarisations(const std::string& name) {
  if (name == "both") return {Polarisation::longitudinal, Polarisation::transverse};
  if (name == "longitudinal") return {Polarisation::longitudinal};
  if (name == "transverse") return {Polarisation::transverse};
  throw InputError(fmt::format("polarisation = '{}': must be 'longitudinal', 'transverse' or 'both'", name));
}

py::dict sound(const Packing& p, const std::string& polarisation, const std::vector<double>& strains, double wavelength,
               double slab, int planes, const std::optional<double>& alpha, const std::optional<double>& pulse_friction,
               bool force, const py::object& progress) {
  SoundSettings s;
  s.polarisations = polarisations(polarisation);
  s.strains = strains;
  s.wavelength_diameters = wavelength;
  s.slab_diameters = slab;
  if (planes < 4) throw InputError(fmt::format("planes = {}: must be >= 4", planes));
  s.planes = planes;
  s.check_planes = std::min(4, planes);
  s.alpha = alpha;
  s.friction = pulse_friction;
  s.grain_density = p.state.record.material.density;
  s.validate();
  System packing = p.state.system;
  nlohmann::json summary;
  SoundExperiment e;
  {
    const py::gil_scoped_release release;
    const JudgedPacking judged =
        judge_packing(packing, p.state.record, p.source, {}, force, "a pulse needs a packing at rest");
    e = sound_experiment(packing, s, python_progress(progress));
    summary = judged_packing_json(p.source, judged);
    summary.update(sound_json(e, s, packing, judged.measures));
  }
  py::dict out = to_python(summary);
  py::list pulses = out["pulses"];
  for (std::size_t k = 0; k < e.pulses.size(); ++k) {
    const PulseRecord& r = e.pulses[k].record;
    py::dict d = pulses[k];
    d["time"] = to_numpy(r.time);
    d["distance"] = to_numpy(r.geometry.distance);
    d["signal"] = to_numpy(r.signal);
  }
  return out;
}

}  // namespace

void bind_measurements(py::module_& m) {
  m.def("moduli", &moduli, py::arg("packing"), py::arg("alpha") = std::vector<double>{0.0, 1.0}, py::arg("method") = "linear",
        py::arg("force") = false, py::arg("polish") = true, py::arg("max_unbalanced") = 1e-4,
        "Elastic moduli of a packing by its exact linear response (docs/linear_response.md), as `granpack moduli "
        "--method linear` reports them: a dict with 'linear' keyed by alpha (str(alpha)), each with K, mu [Pa] (2D: N/m), "
        "K_over_mu, poisson, v_p, v_s [m/s], and the Voigt tensors B, C (6 x 6, 3 x 3 in 2D) as numpy arrays. A frictionless "
        "packing is first polished to rest at fixed cell (polish=False: measured as given). Raises ConvergenceError for a "
        "packing without a rigid, balanced network (force=True measures it anyway) or one that did not come to rest.");
  m.def("modes", &modes, py::arg("packing"), py::arg("alpha") = py::none(), py::arg("method") = "automatic",
        py::arg("count") = 200, py::arg("bins") = 40, py::arg("force") = false,
        "Vibrational modes (docs/modes.md), as `granpack modes` reports them: a dict with omega2 [1/s^2] and participation "
        "(numpy arrays, one per mode, ascending), dos (bins x 4: omega_low, omega_high [rad/s], density, Debye density "
        "[s]), omega_star, the zero and unstable modes. method: 'dense' (whole spectrum), 'lanczos' (the lowest `count`), "
        "'automatic' (dense up to 3000 degrees of freedom).");
  m.def("sound", &sound, py::arg("packing"), py::arg("polarisation") = "both", py::arg("strain") = std::vector<double>{1e-7},
        py::arg("wavelength") = 10.0, py::arg("slab") = 1.0, py::arg("planes") = 24, py::arg("alpha") = py::none(),
        py::arg("pulse_friction") = kModuliFriction, py::arg("force") = false, py::arg("progress") = py::none(),
        "Sound pulses through a long packing (docs/sound.md), as `granpack sound` reports them: a dict with 'pulses', each "
        "with its speeds [m/s] beside the linear response's, the linearity check, dispersion, and time [s], distance [m] "
        "and signal (time x planes, mean displacement [m]) as numpy arrays. wavelength and slab in mean grain diameters; "
        "pulse_friction=None keeps the packing's own Coulomb coefficient. progress(what, fraction) is called as it runs; "
        "Ctrl-C stops it.");
}

}  // namespace granpack::python
