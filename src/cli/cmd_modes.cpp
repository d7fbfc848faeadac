// granpack modes: the vibrational modes of a packing (docs/modes.md). Writes
// summary.json (counts, zero and unstable modes, omega*, the Debye speeds),
// modes.csv (omega and participation ratio per mode), dos.csv (the density
// of states beside the Debye law) and dos.png (python/plot_modes.py).
#include <fmt/format.h>

#include <cstdlib>
#include <numbers>

#include "cli/commands.h"
#include "cli/equilibrium_options.h"
#include "cli/run_output.h"
#include "cli/python_scripts.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "io/state_file.h"
#include "workflow/modes_job.h"
#include "workflow/packing_gates.h"

namespace granpack::cli {

namespace {

using json = nlohmann::json;

struct ModesCliOptions {
  std::string in, out;
  ModesRequest request;
  bool force = false, no_plots = false;
  EquilibriumOptions equilibrium;
};

void run_modes(const ModesCliOptions& o) {
  RunOutput out(o.out, "modes");
  io::LoadedState loaded = io::read_state_file(o.in);
  System& packing = loaded.system;
  const JudgedPacking judged = judge_packing(packing, loaded.record, o.in, o.equilibrium.tolerances, o.force,
                                             "its modes would be those of a state that moves");
  fmt::print("{}\n", verdict_line("modes", judged.verdict));
  const ModesReport report = modes_report(packing, o.request);
  const VibrationalModes& modes = report.modes;

  std::string csv = "index,omega2_1_s2,omega_rad_s,frequency_Hz,participation\n";
  for (Eigen::Index k = 0; k < modes.eigenvalues.size(); ++k) {
    const double w = std::sqrt(std::max(modes.eigenvalues(k), 0.0));
    csv += fmt::format("{},{:.12g},{:.12g},{:.12g},{:.6g}\n", k, modes.eigenvalues(k), w, w / (2.0 * std::numbers::pi),
                       modes.participation(k));
  }
  io::write_text_atomically(out.file("modes.csv"), csv);
  std::string dos = "omega_low_rad_s,omega_high_rad_s,modes,density_s,debye_density_s\n";
  for (const DosBin& b : report.dos) {
    const std::optional<double> debye = debye_density_per_dof(report, b);
    dos += fmt::format("{:.10g},{:.10g},{},{:.10g},{}\n", b.omega_low, b.omega_high, b.modes, b.density,
                       debye ? fmt::format("{:.10g}", *debye) : "");
  }
  io::write_text_atomically(out.file("dos.csv"), dos);
  json summary = judged_packing_json(o.in, judged);
  summary.update(modes_json(report));
  out.write_summary(summary);
  if (!o.no_plots) {
    const std::string cmd =
        fmt::format("'{}' '{}' '{}'", GRANPACK_PYTHON, python_script("plot_modes.py").string(), out.dir().string());
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error(fmt::format("plotting failed: {}", cmd));
  }
  const PlateauOnset& plateau = report.plateau;
  const std::optional<double> onset = plateau.omega;
  const double w_lowest = [&] {
    for (Eigen::Index k = 0; k < modes.eigenvalues.size(); ++k)
      if (modes.vibrates(k)) return std::sqrt(modes.eigenvalues(k));
    return 0.0;
  }();
  if (modes.springs == Springs::own)
    fmt::print("modes: the packing's own springs (held by friction): the symmetric part of its tangent, which is {:.2g} "
               "antisymmetric; {} grains on two contacts kept as struts, whose roll gives {} modes of |omega^2| <= {:.3g} "
               "1/s^2 ({} unstable: a strut in compression)\n",
               modes.stiffness_antisymmetry, modes.struts, modes.strut_modes, modes.strut_mode_bound, modes.unstable_strut_modes);
  fmt::print("modes: {} of {} dofs ({}, {}), {} zero (expected {}), {} unstable; lowest omega {:.6g} rad/s; omega* {}; "
             "{:.1f} s -> {}\n",
             modes.eigenvalues.size(), modes.dofs, to_string(modes.method), modes.converged ? "converged" : "NOT converged",
             modes.zero_modes, modes.expected_zero_modes, modes.unstable_modes, w_lowest,
             onset ? fmt::format("{}{:.6g} rad/s", plateau.upper_bound ? "<= " : "", *onset) : plateau.note, modes.seconds, o.out);
  if (!modes.converged) throw PhysicsError(fmt::format("modes: {}", modes.message));
}

}  // namespace

void add_modes_command(CLI::App& app) {
  auto o = std::make_shared<ModesCliOptions>();
  auto* cmd = app.add_subcommand("modes", "Vibrational modes and density of states of a packing (docs/modes.md)");
  cmd->add_option("--in", o->in, "packing.h5 at equilibrium")->required();
  cmd->add_option("--out", o->out, "output directory (summary.json, modes.csv, dos.csv, dos.png)")->required();
  cmd->add_option("--method", o->request.method,
                  "dense (the whole spectrum), lanczos (the lowest --count modes), or automatic (dense up to 3000 degrees "
                  "of freedom)")
      ->check(CLI::IsMember({"automatic", "dense", "lanczos"}))
      ->capture_default_str();
  cmd->add_option("--count", o->request.count, "lanczos: modes above the zero modes")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--alpha", o->request.alpha, "tangential stiffness scale in [0, 1] of fresh springs (default: the packing's law)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--springs", o->request.springs, springs_choices)
      ->check(CLI::IsMember({"auto", "fresh", "own"}))
      ->capture_default_str();
  cmd->add_option("--bins", o->request.bins, "bins of the density of states")->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_flag("--force", o->force, "compute on a packing that is not at equilibrium (recorded in summary.json)");
  cmd->add_flag("--no-plots", o->no_plots, "skip the figure");
  o->equilibrium.add_to(*cmd);
  cmd->callback([o] { run_modes(*o); });
}

}  // namespace granpack::cli
