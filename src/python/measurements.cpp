#include "python/measurements.h"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <optional>

#include "core/error.h"
#include "workflow/modes_job.h"
#include "workflow/packing_gates.h"
#include "workflow/moduli_report.h"
#include "workflow/moduli_job.h"
#include "io/atomic_write.h"
#include "workflow/sound_job.h"
#include "python/arguments.h"
#include "python/convergence.h"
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

py::dict moduli(const py::object& packing_or_path, const py::object& alpha, const std::string& method, bool force, bool polish,
                double max_unbalanced, const py::object& strain, const std::string& tangential,
                double friction_coefficient, double damping, double relative_tolerance, std::uint64_t max_steps,
                const std::string& springs, bool at_own_friction, const py::object& progress) {
  const py::object held = packing_argument(packing_or_path);
  const Packing& p = held.cast<const Packing&>();
  ModuliRequest request;
  request.method = method;
  request.springs = springs;
  request.at_own_friction = at_own_friction;
  if (!alpha.is_none()) request.alphas = number_list_argument(alpha, "alpha");
  else request.alphas = {0.0, 1.0};  // fresh springs: both ends of Fig. 7
  request.strains = number_list_argument(strain, "strain");
  request.tangential = tangential;
  request.friction = friction_coefficient;
  request.damping = damping;
  request.relative_tolerance = relative_tolerance;
  request.max_steps = max_steps;
  request.validate();
  System packing = p.state.system;  // the polish moves grains: the Packing stays as read
  require_moduli_memory(packing, p.source, request);
  request = resolve_springs(request, packing, !alpha.is_none());
  const std::vector<double>& alphas = request.alphas;
  nlohmann::json summary;
  ModuliTally tally;
  std::optional<std::string> failure;
  {
    const py::gil_scoped_release release;
    ModuliStartSettings s;
    s.own_springs = request.springs == "own";
    s.max_unbalanced = max_unbalanced;
    s.force = force;
    s.linear = request.linear();
    s.no_polish = !polish;
    s.no_polish_name = "polish=False";
    const ModuliStart start = start_moduli(packing, p.state.record, p.source, s);
    ModuliReporter report;
    // Ctrl-C is seen after each strain step and stops the run.
    report.step = [&](const nlohmann::json& record, const std::string&) {
      const py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none()) progress(to_python(record));
    };
    tally = measure_moduli(packing, request, start, report);
    summary = moduli_summary_head(packing, start, p.source, method, alphas);
    summary.update(moduli_results_json(request, tally));
    failure = polish_failure(start);
  }
  py::dict out = to_python(summary);
  if (failure) throw PhysicsError(*failure);
  if (!tally.all_converged)
    raise_not_converged(fmt::format("a strain-step relaxation did not reach its tolerance within max_steps = {}; raise "
                                    "max_steps or damping",
                                    max_steps),
                        out);
  return out;
}

py::dict modes(const py::object& packing_or_path, const std::optional<double>& alpha, const std::string& method, int count, int bins,
               const std::string& springs, bool force) {
  const py::object held = packing_argument(packing_or_path);
  const Packing& p = held.cast<const Packing&>();
  ModesRequest request;
  request.alpha = alpha;
  request.method = method;
  request.count = count;
  request.bins = bins;
  request.springs = springs;
  System packing = p.state.system;
  nlohmann::json summary;
  ModesReport report;
  {
    const py::gil_scoped_release release;
    const JudgedPacking judged = judge_packing(packing, p.state.record, p.source, {}, force,
                                               "its modes would be those of a state that moves");
    report = modes_report(packing, request);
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

py::dict sound(const py::object& packing_or_path, const std::string& polarisation, const py::object& strain, double wavelength,
               double slab, int planes, const std::optional<double>& alpha, const std::optional<double>& pulse_friction,
               bool force, const std::string& engine, int mpi, const std::string& lammps, const std::string& mpi_launcher,
               const std::optional<std::string>& lammps_dir, const py::object& progress) {
  const py::object held = packing_argument(packing_or_path);
  const Packing& p = held.cast<const Packing&>();
  SoundRequest request;
  request.polarisation = polarisation;
  request.strains = number_list_argument(strain, "strain");
  request.wavelength = wavelength;
  request.slab = slab;
  request.planes = planes;
  request.alpha = alpha;
  request.pulse_friction = pulse_friction;
  request.engine = engine;
  request.mpi = mpi;
  request.lammps = lammps;
  request.mpi_launcher = mpi_launcher;
  const SoundSettings s = sound_settings(request, p.state.record.material.density);
  const std::filesystem::path decks = lammps_dir ? std::filesystem::path(*lammps_dir)
                                      : engine == "lammps" ? io::fresh_temporary_folder("granpack-lammps")
                                                           : std::filesystem::path();
  const std::unique_ptr<PulseEngine> pulse_runner = pulse_engine(request, decks);
  System packing = p.state.system;
  nlohmann::json summary;
  SoundExperiment e;
  {
    const py::gil_scoped_release release;
    const JudgedPacking judged =
        judge_packing(packing, p.state.record, p.source, {}, force, "a pulse needs a packing at rest");
    e = sound_experiment(packing, s, python_progress(progress), pulse_runner.get());
    summary = judged_packing_json(p.source, judged);
    summary.update(sound_json(e, s, packing, judged.measures));
    if (engine == "lammps") summary["lammps_dir"] = decks.string();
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
  m.def("moduli", &moduli, py::arg("packing"), py::arg("alpha") = py::none(), py::arg("method") = "linear",
        py::arg("force") = false, py::arg("polish") = true, py::arg("max_unbalanced") = ModuliStartSettings{}.max_unbalanced,
        py::arg("strain") = ModuliRequest{}.strains, py::arg("tangential") = ModuliRequest{}.tangential,
        py::arg("friction_coefficient") = ModuliRequest{}.friction, py::arg("damping") = ModuliRequest{}.damping,
        py::arg("relative_tolerance") = ModuliRequest{}.relative_tolerance, py::arg("max_steps") = ModuliRequest{}.max_steps,
        py::arg("springs") = ModuliRequest{}.springs, py::arg("at_own_friction") = ModuliRequest{}.at_own_friction,
        py::arg("progress") = py::none(),
        "Elastic moduli of a packing (a granpack.Packing or the path of a packing file), as `granpack moduli` reports them: method 'linear' (the exact linear response, "
        "docs/linear_response.md), 'dynamic' (the paper's strain steps, docs/physics.md) or 'both'. A dict with 'linear' "
        "and/or 'dynamic' keyed by alpha as the summary writes it ('1', '0.5', '0.3333333333333333': the shortest text "
        "that reads back as the number), each with K, mu [Pa] (2D: N/m), K_over_mu, poisson, v_p, v_s "
        "[m/s], and the Voigt tensors (B, B_affine; linear also C, C_affine; 6 x 6, 3 x 3 in 2D) as numpy arrays. The "
        "strain steps take strain (the amplitudes d), tangential ('mindlin' or 'microslip'), friction_coefficient, "
        "damping [1/s] (0: the default), relative_tolerance and max_steps (per relaxation); progress(record) gets each "
        "step's log record. A frictionless packing is first polished to rest at fixed cell for the linear response "
        "(polish=False: measured as given). springs: 'fresh' (F_t = 0 at alpha k_t, the paper's), 'own' (a packing "
        "held by friction, with its own tangential forces and law: its alpha, the non-symmetric tangent; 'linear' then "
        "has 'sliding'; with at_own_friction=True, 'dynamic_own_friction' holds the strain steps at its mu_f, slow) or 'auto' (own where the packing is "
        "held by friction). alpha=None: 0 and 1 with fresh springs, the law's with its own. The defaults are not the command's (dynamic at alpha 1, the paper's method): "
        "here the exact linear response at alpha 0 and 1, which is faster and needs no strain amplitude. Raises ConvergenceError for a packing without a rigid, balanced network "
        "(force=True measures it anyway), one that did not come to rest, or a strain step that did not relax (its "
        "`result` holds the report).");
  m.def("modes", &modes, py::arg("packing"), py::arg("alpha") = py::none(), py::arg("method") = ModesRequest{}.method,
        py::arg("count") = ModesRequest{}.count, py::arg("bins") = ModesRequest{}.bins,
        py::arg("springs") = ModesRequest{}.springs, py::arg("force") = false,
        "Vibrational modes (docs/modes.md), as `granpack modes` reports them: a dict with omega2 [1/s^2] and participation "
        "(numpy arrays, one per mode, ascending), dos (bins x 4: omega_low, omega_high [rad/s], density, Debye density "
        "[s]), omega_star, the zero and unstable modes. method: 'dense' (whole spectrum), 'lanczos' (the lowest `count`), "
        "'automatic' (dense up to 3000 degrees of freedom). springs: as moduli's (a packing held by friction: its own, and the "
        "modes are those of the tangent's symmetric part).");
  m.def("sound", &sound, py::arg("packing"), py::arg("polarisation") = SoundRequest{}.polarisation,
        py::arg("strain") = SoundRequest{}.strains, py::arg("wavelength") = SoundRequest{}.wavelength,
        py::arg("slab") = SoundRequest{}.slab, py::arg("planes") = SoundRequest{}.planes, py::arg("alpha") = py::none(),
        py::arg("pulse_friction") = SoundRequest{}.pulse_friction, py::arg("force") = false,
        py::arg("engine") = SoundRequest{}.engine, py::arg("mpi") = SoundRequest{}.mpi, py::arg("lammps") = SoundRequest{}.lammps,
        py::arg("mpi_launcher") = SoundRequest{}.mpi_launcher, py::arg("lammps_dir") = py::none(), py::arg("progress") = py::none(),
        "Sound pulses through a long packing (docs/sound.md), as `granpack sound` reports them: a dict with 'pulses', each "
        "with its speeds [m/s] beside the linear response's, the linearity check, dispersion, and time [s], distance [m] "
        "and signal (time x planes, mean displacement [m]) as numpy arrays. wavelength and slab in mean grain diameters; "
        "pulse_friction=None keeps the packing's own Coulomb coefficient. engine='lammps' runs the pulses on LAMMPS "
        "(docs/sound.md \"Pulses on LAMMPS\"; mpi ranks, the lammps executable, the mpi_launcher), its decks in lammps_dir "
        "(None: a new temporary folder, named in the dict's 'lammps_dir'). progress(what, fraction) is called as it runs; "
        "Ctrl-C stops it.");
}

}  // namespace granpack::python
