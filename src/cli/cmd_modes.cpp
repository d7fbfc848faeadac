// granpack modes: the vibrational modes of a packing (docs/modes.md). Writes
// summary.json (counts, zero and unstable modes, omega*, the Debye speeds),
// modes.csv (omega and participation ratio per mode), dos.csv (the density
// of states beside the Debye law) and dos.png (python/plot_modes.py).
#include <fmt/format.h>

#include <cstdlib>
#include <numbers>

#include "cli/commands.h"
#include "cli/equilibrium_options.h"
#include "cli/measures_json.h"
#include "cli/run_output.h"
#include "core/error.h"
#include "dynamics/integrator.h"
#include "io/atomic_write.h"
#include "io/state_file.h"
#include "measure/packing_measures.h"
#include "response/linear_response.h"
#include "response/vibrational_modes.h"

namespace granpack::cli {

namespace {

using json = nlohmann::json;

struct ModesCliOptions {
  std::string in, out, method = "automatic";
  std::optional<double> alpha;
  int count = 200, bins = 40;
  bool force = false, plots = true;
  EquilibriumOptions equilibrium;
};

ModesMethod method_of(const std::string& name) {
  if (name == "dense") return ModesMethod::dense;
  if (name == "lanczos") return ModesMethod::lanczos;
  return ModesMethod::automatic;
}

void run_modes(const ModesCliOptions& o) {
  if (o.bins < 1) throw InputError(fmt::format("--bins {}: must be >= 1", o.bins));
  io::LoadedState loaded = io::read_state_file(o.in);
  System& packing = loaded.system;
  prime_forces(packing);
  const PackingMeasures measures = measure_packing(packing);
  const EquilibriumVerdict verdict = recorded_verdict(packing, measures, loaded.record, o.in, o.equilibrium.tolerances);
  if (!verdict.at_equilibrium && !o.force)
    throw InputError(fmt::format("--in {}: not at equilibrium ({}); its modes would be those of a state that moves (--force "
                                 "computes them anyway)",
                                 o.in, verdict.summary()));
  fmt::print("{}\n", verdict_line("modes", verdict));
  ModesOptions mo;
  mo.alpha = o.alpha;
  mo.method = method_of(o.method);
  mo.count = o.count;
  LinearResponseOptions lo;
  lo.alpha = o.alpha;
  const LinearResponse response = linear_response(packing, lo);
  const VibrationalModes modes = vibrational_modes(packing, mo);

  RunOutput out(o.out, "modes");
  const bool two_d = packing.dim() == 2;
  std::optional<DebyeLaw> debye;
  if (response.ok() && response.B_moduli.shear > 0.0) {
    const double rho = modes.network_mass / modes.volume;
    const double M = response.B_moduli.bulk + (two_d ? 1.0 : 4.0 / 3.0) * response.B_moduli.shear;
    debye = DebyeLaw{packing.dim(), modes.volume, std::sqrt(M / rho), std::sqrt(response.B_moduli.shear / rho)};
  }
  std::string csv = "index,omega2_1_s2,omega_rad_s,frequency_Hz,participation\n";
  for (Eigen::Index k = 0; k < modes.eigenvalues.size(); ++k) {
    const double w = std::sqrt(std::max(modes.eigenvalues(k), 0.0));
    csv += fmt::format("{},{:.12g},{:.12g},{:.12g},{:.6g}\n", k, modes.eigenvalues(k), w, w / (2.0 * std::numbers::pi),
                       modes.participation(k));
  }
  io::write_text_atomically(out.file("modes.csv"), csv);
  std::string dos = "omega_low_rad_s,omega_high_rad_s,modes,density_s,debye_density_s\n";
  for (const DosBin& b : density_of_states(modes, o.bins)) {
    const double mid = 0.5 * (b.omega_low + b.omega_high);
    dos += fmt::format("{:.10g},{:.10g},{},{:.10g},{}\n", b.omega_low, b.omega_high, b.modes, b.density,
                       debye ? fmt::format("{:.10g}", debye->density(mid) / static_cast<double>(modes.dofs)) : "");
  }
  io::write_text_atomically(out.file("dos.csv"), dos);

  const PlateauOnset plateau = plateau_onset(modes, o.bins);
  const std::optional<double> onset = plateau.omega;
  json summary;
  summary["input"] = o.in;
  summary["equilibrium"] = equilibrium_json(verdict);
  summary["forced"] = !verdict.at_equilibrium;
  summary["pressure"] = measures.pressure;
  summary["units"] = {{"pressure", two_d ? "N/m" : "Pa"}, {"omega", "rad/s"}};
  summary["method"] = to_string(modes.method);
  summary["whole_spectrum"] = modes.whole_spectrum;
  summary["converged"] = modes.converged;
  summary["message"] = modes.message;
  summary["alpha"] = modes.alpha;
  summary["rotations"] = modes.rotations;
  summary["grains"] = modes.grains;
  summary["network_grains"] = modes.network_grains;
  summary["network_contacts"] = modes.network_contacts;
  summary["removed"] = modes.rattlers;
  summary["dofs"] = modes.dofs;
  summary["modes_computed"] = modes.eigenvalues.size();
  summary["zero_modes"] = modes.zero_modes;
  summary["expected_zero_modes"] = modes.expected_zero_modes;
  summary["unstable_modes"] = modes.unstable_modes;
  summary["zero_tolerance_1_s2"] = modes.zero_tolerance;
  summary["seconds"] = modes.seconds;
  summary["debye"] = debye ? json{{"v_p_m_s", debye->v_p},
                                 {"v_s_m_s", debye->v_s},
                                 {"rho", modes.network_mass / modes.volume},
                                 {"omega_D_rad_s", debye->debye_frequency(packing.dim() * static_cast<double>(modes.network_grains))}}
                           : json(nullptr);
  summary["omega_star"] = {{"omega_rad_s", onset ? json(*onset) : json(nullptr)},
                           {"upper_bound", plateau.upper_bound},
                           {"note", plateau.note},
                           {"criterion", fmt::format("peak of D(omega) / omega^{} over {} bins, resolved with 3 or more occupied bins below it",
                                                        packing.dim() - 1, o.bins)}};
  double mean_pr = 0.0;
  for (Eigen::Index k = 0; k < modes.participation.size(); ++k) mean_pr += modes.participation(k);
  summary["mean_participation"] = modes.participation.size() ? mean_pr / static_cast<double>(modes.participation.size()) : 0.0;
  out.write_summary(summary);
  if (o.plots) {
    const std::string cmd =
        fmt::format("'{}' '{}/python/plot_modes.py' '{}'", GRANPACK_PYTHON, GRANPACK_SOURCE_DIR, out.dir().string());
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error(fmt::format("plotting failed: {}", cmd));
  }
  const double w_lowest = [&] {
    for (Eigen::Index k = 0; k < modes.eigenvalues.size(); ++k)
      if (modes.eigenvalues(k) > modes.zero_tolerance) return std::sqrt(modes.eigenvalues(k));
    return 0.0;
  }();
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
  cmd->add_option("--method", o->method,
                  "dense (the whole spectrum), lanczos (the lowest --count modes), or automatic (dense up to 3000 degrees "
                  "of freedom)")
      ->check(CLI::IsMember({"automatic", "dense", "lanczos"}))
      ->capture_default_str();
  cmd->add_option("--count", o->count, "lanczos: modes above the zero modes")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--alpha", o->alpha, "tangential stiffness scale in [0, 1] (default: the packing's law)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--bins", o->bins, "bins of the density of states")->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_flag("--force", o->force, "compute on a packing that is not at equilibrium (recorded in summary.json)");
  cmd->add_flag("!--no-plots", o->plots, "skip the figure");
  o->equilibrium.add_to(*cmd);
  cmd->callback([o] { run_modes(*o); });
}

}  // namespace granpack::cli
