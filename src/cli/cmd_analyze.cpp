// granpack analyze: the microstructure of a packing (docs/analysis.md; the
// paper's Sec. IV H). Always: contacts per grain, the
// normal-force distribution P(f/<f>) and the fabric tensor (isotropy check).
//   --zeta    the zeta-network (Eq. (52)): mu(zeta) and Z(zeta) from the
//             exact linear response (response/contact_moduli.h), zeta.csv;
//   --chains  maximum-force paths along --chain-axis that span the cell
//             (measure/force_chains.h) and the network of forces above the
//             mean: chains.vtk, network.vtk (ParaView), chains.dump (the
//             grains) and chains.data (LAMMPS data with the chain contacts
//             as bonds, for OVITO), chains.png and network.png
//             (python/render_chains.py).
// summary.json (with the equilibrium verdict of the packing as read,
// measure/equilibrium.h), contacts_per_grain.csv, force_distribution.csv.
// The work: workflow/analyze_job.h. Exit 2 for bad input (missing
// file, bad axis; for --zeta a packing without a rigid backbone or out of
// balance with fresh springs, unless --force), 1 when the linear response
// of the network fails.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cstdlib>

#include "cli/commands.h"
#include "cli/equilibrium_options.h"
#include "cli/run_output.h"
#include "cli/python_scripts.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "io/force_network_files.h"
#include "io/lammps_dump.h"
#include "io/state_file.h"
#include "workflow/analyze_job.h"

namespace granpack::cli {

namespace {

using nlohmann::json;

struct AnalyzeOptions {
  std::string in, out;
  AnalyzeRequest request;
  EquilibriumOptions equilibrium;
};

std::string segments_csv(const std::vector<io::ForceSegment>& segments) {
  std::string csv = "path,x0_m,y0_m,z0_m,x1_m,y1_m,z1_m,force_N\n";
  for (const auto& s : segments)
    csv += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", s.path, s.from.x(), s.from.y(), s.from.z(),
                       s.to.x(), s.to.y(), s.to.z(), s.force);
  return csv;
}

void render(const std::filesystem::path& csv, const std::filesystem::path& png, int axis, int dim, const std::string& title) {
  const std::string cmd = fmt::format("'{}' '{}' --in '{}' --out '{}' --axis {} --dim {} --title '{}'", GRANPACK_PYTHON,
                                      python_script("render_chains.py").string(), csv.string(), png.string(), "xyz"[axis], dim,
                                      title);
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(fmt::format("rendering {} failed: {}", png.string(), cmd));
}

void write_chains(const System& packing, const ChainNetwork& net, std::size_t spanning, RunOutput& out) {
  io::write_vtk_segments(out.file("chains.vtk"), "granpack force chains (maximum-force paths spanning the cell)", net.chains);
  io::write_vtk_segments(out.file("network.vtk"), "granpack force network (contacts with |F| > <|F|>)", net.network);
  io::write_lammps_dump(out.file("chains.dump"), packing.cell(), packing.particles(), static_cast<std::int64_t>(packing.step));
  io::write_lammps_bond_data(out.file("chains.data"), packing.cell(), packing.particles(), net.bonds);
  io::write_text_atomically(out.file("chains.csv"), segments_csv(net.chains));
  io::write_text_atomically(out.file("network.csv"), segments_csv(net.network));
  render(out.file("chains.csv"), out.file("chains.png"), net.axis, packing.dim(),
         fmt::format("{} spanning maximum-force paths", spanning));
  render(out.file("network.csv"), out.file("network.png"), net.axis, packing.dim(), "contact forces above the mean");
}

// contacts_per_grain.csv, force_distribution.csv and zeta.csv from the analysis.
void write_tables(const PackingAnalysis& a, RunOutput& out) {
  const json& c = a.summary["contacts_per_grain"];
  std::string grains = "k,count\n";
  for (std::size_t i = 0; i < c["k"].size(); ++i) grains += fmt::format("{},{}\n", c["k"][i].get<std::size_t>(), c["count"][i].get<std::size_t>());
  io::write_text_atomically(out.file("contacts_per_grain.csv"), grains);
  const json& fd = a.summary["force_distribution"];
  std::string forces = "f_over_mean,P\n";
  for (std::size_t i = 0; i < fd["P"].size(); ++i)
    forces += fmt::format("{:.6g},{:.10g}\n", fd["f_over_mean"][i].get<double>(), fd["P"][i].get<double>());
  io::write_text_atomically(out.file("force_distribution.csv"), forces);
  if (a.zeta.empty()) return;
  std::string zeta = "zeta_over_mean_f,Z,mu,mu_xy,contacts,dsigma_xy\n";
  for (const ZetaRow& r : a.zeta)
    zeta += fmt::format("{:.8g},{:.8g},{:.10g},{:.10g},{},{:.10g}\n", r.zeta_over_mean_force, r.Z, r.mu, r.mu_xy, r.contacts,
                        r.dsigma_xy);
  io::write_text_atomically(out.file("zeta.csv"), zeta);
}

void run_analyze(AnalyzeOptions o) {
  RunOutput out(o.out, "analyze");
  io::LoadedState loaded = io::read_state_file(o.in);
  System& packing = loaded.system;
  o.request.tolerances = o.equilibrium.tolerances;
  const auto t0 = std::chrono::steady_clock::now();
  const PackingAnalysis a = analyze_packing(packing, loaded.record, o.in, o.request);
  write_tables(a, out);
  if (a.chains) write_chains(packing, *a.chains, a.summary["chains"]["spanning"].get<std::size_t>(), out);
  json summary = a.summary;
  summary["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.write_summary(summary);
  const json& fabric = summary["fabric"];
  fmt::print("analyze: {} grains, Z = {:.4f} (non-rattler {:.4f}), {}, fabric anisotropy {:.3g} (isotropic within {:.3g}){}{} -> {}\n",
             packing.size(), summary["Z"].get<double>(), summary["Z_nonrattler"].get<double>(), structure_line(summary),
             fabric["anisotropy"].get<double>(), fabric["isotropic_within"].get<double>(),
             o.request.zeta ? fmt::format(", mu_full = {:.6g} ({})", summary["zeta"]["mu_full"].get<double>(),
                                          summary["zeta"]["transition"].get<std::string>())
                            : "",
             o.request.chains ? fmt::format(", {} of {} paths span", summary["chains"]["spanning"].get<std::size_t>(),
                                            summary["chains"]["paths"].get<std::size_t>())
                              : "",
             o.out);
  fmt::print("{}\n", verdict_line("analyze", a.verdict));
  if (a.gate.forced)
    fmt::print("analyze: --force: the zeta network measured although {} fail\n", fmt::join(a.gate.failed_names(), ", "));
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = app.add_subcommand("analyze", "Microstructure of a packing: contacts per grain, P(f/<f>), fabric, zeta-network, force chains (docs/analysis.md)");
  cmd->add_option("--in", o->in, "packing.h5 (for a uniaxially compressed frictional packing, chains (a): prepare --protocol uniaxial)")->required();
  cmd->add_option("--out", o->out, "output directory (summary.json, contacts_per_grain.csv, force_distribution.csv, ...)")->required();
  cmd->add_flag("--zeta", o->request.zeta, "zeta-network: mu(zeta) and Z(zeta) vs zeta/<F> (Eq. (52)) from the exact linear response -> zeta.csv");
  cmd->add_flag("--chains", o->request.chains, "force chains: chains.vtk, network.vtk, chains.dump, chains.data, chains.png, network.png");
  cmd->add_option("--chain-axis", o->request.chain_axis, "axis the chains run along (default z; y in 2D)")->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_option("--alpha", o->request.alpha, "tangential stiffness scale of the zeta-network response, in [0, 1]");
  cmd->add_option("--strain", o->request.strain, "shear step d: zeta.csv's dsigma_xy = 2 mu_xy(zeta) d (the response is linear)");
  cmd->add_option("--points", o->request.points, "number of cut-offs zeta from 0 to the largest force");
  cmd->add_flag("--force", o->request.force, "run --zeta on a packing without a rigid backbone or out of balance with fresh springs");
  cmd->add_option("--max-unbalanced", o->request.max_unbalanced,
                  "--zeta: largest force ratio (all grains) accepted of the packing with fresh springs (F_t = 0)");
  o->equilibrium.add_to(*cmd);
  cmd->callback([o] { run_analyze(*o); });
}

}  // namespace granpack::cli
