// granpack sound: the pulse experiment on a packing (docs/sound.md). Writes
// summary.json (speeds from the pulses beside the linear response's, the
// linearity check, dispersion and attenuation), one waveforms CSV per pulse,
// arrivals.csv, dispersion.csv, and the figures (arrival-time diagram and
// waveforms, python/plot_sound.py); with --engine lammps, each pulse's
// deck, data file, log and signals under lammps/.
#include <fmt/format.h>

#include <cstdlib>

#include "cli/commands.h"
#include "cli/parse_errors.h"
#include "cli/equilibrium_options.h"
#include "cli/run_output.h"
#include "cli/python_scripts.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "io/state_file.h"
#include "workflow/sound_job.h"

namespace granpack::cli {

namespace {

using json = nlohmann::json;

struct SoundOptions {
  std::string in, out;
  SoundRequest request;
  std::string friction = "1e6";  // a number, or "packing"
  bool force = false, no_plots = false;
  EquilibriumOptions equilibrium;
};

std::string pulse_name(const PulseMeasurement& m) { return fmt::format("{}_{:.0e}", to_string(m.polarisation), m.strain); }

std::string waveforms_csv(const PulseRecord& r) {
  std::string csv = "time_s";
  for (double x : r.geometry.distance) csv += fmt::format(",x_{:.6g}m", x);
  csv += "\n";
  for (std::size_t a = 0; a < r.time.size(); ++a) {
    csv += fmt::format("{:.10g}", r.time[a]);
    for (Eigen::Index k = 0; k < r.signal.cols(); ++k) csv += fmt::format(",{:.10g}", r.signal(static_cast<Eigen::Index>(a), k));
    csv += "\n";
  }
  return csv;
}

void run_sound(SoundOptions o) {
  if (o.friction == "packing") {
    o.request.pulse_friction = std::nullopt;
  } else {
    try {
      o.request.pulse_friction = std::stod(o.friction);
    } catch (const std::exception&) {
      throw InputError(fmt::format("--pulse-friction {}: must be a number > 0 or 'packing'", o.friction));
    }
  }
  RunOutput out(o.out, "sound");
  io::LoadedState loaded = io::read_state_file(o.in);
  System& packing = loaded.system;
  const SoundSettings s = sound_settings(o.request, loaded.record.material.density);
  const std::unique_ptr<PulseEngine> engine = pulse_engine(o.request, out.dir() / "lammps");
  const JudgedPacking judged =
      judge_packing(packing, loaded.record, o.in, o.equilibrium.tolerances, o.force, "a pulse needs a packing at rest");
  fmt::print("{}\n", verdict_line("sound", judged.verdict));

  if (o.request.engine == "lammps")
    fmt::print("sound: pulses on LAMMPS, {} MPI rank{}; decks, data files and logs in {}\n", o.request.mpi,
               o.request.mpi > 1 ? "s" : "", (out.dir() / "lammps").string());
  const SoundExperiment e = sound_experiment(
      packing, s, [&](const std::string& what, double f) { out.progress(fmt::format("sound: {}: {:.0f} %", what, 100.0 * f)); },
      engine.get());
  out.end_progress();

  std::string arrivals_csv = "pulse,distance_m,first_break_s,peak_s,peak_amplitude_m,grains\n";
  std::string dispersion_csv = "pulse,frequency_Hz,phase_velocity_m_s,attenuation_1_m,Q\n";
  for (const PulseMeasurement& m : e.pulses) {
    const std::string name = pulse_name(m), file = fmt::format("waveforms_{}.csv", name);
    io::write_text_atomically(out.file(file), waveforms_csv(m.record));
    for (std::size_t k = 0; k < m.record.geometry.distance.size(); ++k)
      arrivals_csv += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{}\n", name, m.record.geometry.distance[k],
                                  m.arrivals.first_break[k], m.arrivals.peak[k], m.arrivals.peak_amplitude[k],
                                  m.record.plane_grains[k]);
    for (const SpectralPoint& sp : m.dispersion)
      dispersion_csv += fmt::format("{},{:.10g},{:.10g},{:.10g},{}\n", name, sp.frequency, sp.phase_velocity, sp.attenuation,
                                    sp.quality ? fmt::format("{:.10g}", *sp.quality) : "");
    const bool longitudinal = m.polarisation == Polarisation::longitudinal;
    fmt::print("sound: {} strain {:.2g}: v = {:.6g} m/s (peak), {:.6g} (first break); linear response {:.6g} along the "
               "pulse, {:.6g} isotropic (rho = phi rho_g); linearity {:.2g}{}\n",
               to_string(m.polarisation), m.strain, m.arrivals.speed_peak, m.arrivals.speed_first_break,
               longitudinal ? e.predicted_along.longitudinal : e.predicted_along.transverse,
               longitudinal ? e.predicted.longitudinal : e.predicted.transverse, m.linearity_error,
               m.linear ? "" : " (OUTSIDE the linear window)");
  }
  io::write_text_atomically(out.file("arrivals.csv"), arrivals_csv);
  io::write_text_atomically(out.file("dispersion.csv"), dispersion_csv);

  json summary = judged_packing_json(o.in, judged);
  summary.update(sound_json(e, s, packing, judged.measures));
  for (std::size_t k = 0; k < e.pulses.size(); ++k)
    summary["pulses"][k]["waveforms"] = fmt::format("waveforms_{}.csv", pulse_name(e.pulses[k]));
  out.write_summary(summary);

  if (!o.no_plots) {
    const std::string cmd =
        fmt::format("'{}' '{}' '{}'", GRANPACK_PYTHON, python_script("plot_sound.py").string(), out.dir().string());
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error(fmt::format("plotting failed: {}", cmd));
  }
  fmt::print("sound: {} pulses in {:.1f} s -> {}\n", e.pulses.size(), e.seconds, o.out);
}

}  // namespace

void add_sound_command(CLI::App& app) {
  auto o = std::make_shared<SoundOptions>();
  auto* cmd = app.add_subcommand("sound", "Sound pulses through a long packing: speeds, dispersion, attenuation (docs/sound.md)");
  cmd->add_option("--in", o->in, "packing.h5 at equilibrium, long along its first cell axis (prepare --aspect 8,1,1)")
      ->required();
  cmd->add_option("--out", o->out, "output directory (summary.json, waveforms_*.csv, arrivals.csv, dispersion.csv, *.png)")
      ->required();
  cmd->add_option("--polarisation", o->request.polarisation, "longitudinal, transverse or both")
      ->check(CLI::IsMember({"longitudinal", "transverse", "both"}))
      ->capture_default_str();
  add_number_list(*cmd, "--strain", o->request.strains,
                  "peak strain of the pulse; a list repeats the pulse (the smallest must lie inside the linear window; "
                  "default 1e-7)");
  cmd->add_option("--wavelength", o->request.wavelength, "dominant wavelength of the pulse [mean grain diameters]")
      ->capture_default_str();
  cmd->add_option("--slab", o->request.slab, "thickness of the source and recording slabs [mean grain diameters]")
      ->capture_default_str();
  cmd->add_option("--planes", o->request.planes, "recording planes")->check(CLI::Range(4, 1000))->capture_default_str();
  cmd->add_option("--alpha", o->request.alpha,
                  "run with the strain steps' law: fresh springs of stiffness alpha k_t in [0, 1] and no sliding (default: "
                  "the packing's own law)");
  cmd->add_option("--pulse-friction", o->friction,
                  "Coulomb coefficient during the pulse, or 'packing' for the packing's own (whose contacts at the "
                  "Coulomb limit make every amplitude nonlinear); frictional laws only")
      ->capture_default_str();
  cmd->add_option("--engine", o->request.engine,
                  "who runs the pulses: granpack, or lammps (Debian's LAMMPS, frictionless packings or fresh springs; "
                  "docs/sound.md \"Pulses on LAMMPS\")")
      ->check(CLI::IsMember({"granpack", "lammps"}))
      ->capture_default_str();
  cmd->add_option("--mpi", o->request.mpi, "with --engine lammps: MPI ranks (1: LAMMPS alone)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--lammps", o->request.lammps, "with --engine lammps: the LAMMPS executable")->capture_default_str();
  cmd->add_option("--mpi-launcher", o->request.mpi_launcher,
                  "with --engine lammps --mpi K > 1: runs '<launcher> -n K <lammps>'; a program and its options (mpirun, srun, "
                  "'mpirun --oversubscribe')")
      ->capture_default_str();
  cmd->add_flag("--force", o->force, "run on a packing that is not at equilibrium (recorded in summary.json)");
  cmd->add_flag("--no-plots", o->no_plots, "skip the figures");
  o->equilibrium.add_to(*cmd);
  cmd->callback([o] { run_sound(*o); });
}

}  // namespace granpack::cli
