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
// Exit 2 for bad input (missing file, bad axis; for --zeta a packing
// without a rigid backbone or out of balance with fresh springs, unless
// --force: cli/response_gate.h), 1 when the linear response of the network
// fails.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "cli/commands.h"
#include "cli/equilibrium_options.h"
#include "measure/measures_json.h"
#include "measure/response_gate.h"
#include "cli/run_output.h"
#include "core/error.h"
#include "dynamics/integrator.h"
#include "io/atomic_write.h"
#include "io/force_network_files.h"
#include "io/lammps_dump.h"
#include "io/state_file.h"
#include "measure/fabric.h"
#include "measure/force_chains.h"
#include "measure/force_distribution.h"
#include "measure/zeta_network.h"
#include "protocol/relaxation.h"
#include "protocol/strain_step.h"
#include "response/contact_moduli.h"

namespace granpack::cli {

namespace {

using nlohmann::json;

struct AnalyzeOptions {
  std::string in, out, axis;
  bool zeta = false, chains = false, force = false;
  double alpha = 1.0, strain = 1e-6, max_unbalanced = 1e-4;
  std::size_t points = 201;
  EquilibriumOptions equilibrium;
};

// The largest rise of mu(zeta) / mu_full within a window of zeta / <F> of
// this width decides "percolation-like" (Radjai et al.: the modulus appears
// at once when the strong forces join) against "continuous" (the paper, 3D).
constexpr double kRiseWindow = 0.1;
constexpr double kJumpFraction = 0.5;

double max_rise(const std::vector<double>& x, const std::vector<double>& y, double full) {
  double rise = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < x.size(); ++k)
    for (std::size_t l = k + 1; l < x.size() && x[l] - x[k] <= kRiseWindow; ++l) rise = std::max(rise, (y[l] - y[k]) / full);
  return rise;
}

double simple_xy(const Moduli& m) {
  for (const auto& d : m.directions)
    if (d.name == "simple xy") return d.modulus;
  throw std::logic_error("moduli without the simple xy direction");
}

json analyze_zeta(const AnalyzeOptions& o, const System& packing, const std::vector<ContactRecord>& records,
                  const Coordination& coord, RunOutput& out) {
  LinearResponseOptions lo;
  lo.alpha = o.alpha;
  lo.keep_relaxation = true;
  const LinearResponse r = linear_response(packing, lo);
  if (!r.ok())
    throw PhysicsError(fmt::format("zeta network: the linear response of {} failed ({}): {}", o.in, to_string(r.status), r.message));
  const std::vector<VoigtMatrix> b = contact_moduli(packing, records, r);
  const ZetaNetwork z = zeta_network(records, b, coord, zeta_cutoffs(records, o.points));
  const int dim = packing.dim();
  std::string csv = "zeta_over_mean_f,Z,mu,mu_xy,contacts,dsigma_xy\n";
  std::vector<double> x, mu;
  for (const ZetaPoint& p : z.points) {
    const Moduli m = moduli_of(p.sum, dim);
    const double xy = simple_xy(m);
    x.push_back(p.zeta_over_mean);
    mu.push_back(m.shear);
    csv += fmt::format("{:.8g},{:.8g},{:.10g},{:.10g},{},{:.10g}\n", p.zeta_over_mean, p.Z, m.shear, xy, p.contacts,
                       2.0 * xy * o.strain);
  }
  io::write_text_atomically(out.file("zeta.csv"), csv);
  const Moduli full = moduli_of(z.points.back().sum, dim);
  const double rise = max_rise(x, mu, full.shear);
  // The weak network: forces below the mean.
  const ZetaNetwork weak = zeta_network(records, b, coord, {1.0});
  const double mu_weak = moduli_of(weak.points.front().sum, dim).shear;
  return {{"alpha", o.alpha},
          {"mu_full", full.shear},
          {"mu_xy_full", simple_xy(full)},
          {"mu_linear_response", r.B_moduli.shear},
          {"mu_full_relative_difference", (full.shear - r.B_moduli.shear) / std::abs(r.B_moduli.shear)},
          {"unbalanced_force_ratio", r.unbalanced_force_ratio},
          {"mean_force_N", z.mean_force},
          {"max_force_over_mean", z.max_force / z.mean_force},
          {"transition", rise > kJumpFraction ? "percolation-like" : "continuous"},
          {"max_rise_fraction", rise},
          {"criterion", fmt::format("percolation-like when mu(zeta) rises by more than {} of mu_full within a window of "
                                    "zeta/<F> {} wide (largest rise: max_rise_fraction)",
                                    kJumpFraction, kRiseWindow)},
          {"weak_network_mu_fraction", mu_weak / full.shear},
          {"weak_network_Z", weak.points.front().Z},
          {"points", z.points.size()},
          {"strain", o.strain},
          {"units", {{"mu", dim == 2 ? "N/m" : "Pa"}, {"dsigma_xy", dim == 2 ? "N/m" : "Pa"}}},
          {"method", "exact linear response; mu(zeta) = isotropic shear average of the partial B(zeta), mu_xy its simple "
                     "xy shear Dsigma_xy(zeta) / (2 De_xy); dsigma_xy = 2 mu_xy strain"}};
}

std::string segments_csv(const std::vector<io::ForceSegment>& segments) {
  std::string csv = "path,x0_m,y0_m,z0_m,x1_m,y1_m,z1_m,force_N\n";
  for (const auto& s : segments)
    csv += fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}\n", s.path, s.from.x(), s.from.y(), s.from.z(),
                       s.to.x(), s.to.y(), s.to.z(), s.force);
  return csv;
}

void render(const std::filesystem::path& csv, const std::filesystem::path& png, int axis, int dim, const std::string& title) {
  const std::string cmd = fmt::format("'{}' '{}/python/render_chains.py' --in '{}' --out '{}' --axis {} --dim {} --title '{}'",
                                      GRANPACK_PYTHON, GRANPACK_SOURCE_DIR, csv.string(), png.string(), "xyz"[axis], dim, title);
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(fmt::format("rendering {} failed: {}", png.string(), cmd));
}

json analyze_chains(const System& packing, const std::vector<ContactRecord>& records, int axis, double mean_force,
                    RunOutput& out) {
  const ForceChains fc = force_chains(packing, records, {axis, 0.0});
  std::vector<io::ForceSegment> chain_segments, network;
  std::vector<io::Bond> bonds;
  for (std::size_t p = 0; p < fc.spanning.size(); ++p) {
    const ForceChain& c = fc.spanning[p];
    const std::vector<Vec3> x = chain_positions(packing, records, c);
    for (std::size_t k = 0; k < c.contacts.size(); ++k) {
      chain_segments.push_back({x[k], x[k + 1], records[c.contacts[k]].force_on_j.norm(), static_cast<int>(p)});
      bonds.push_back({c.grains[k], c.grains[k + 1], static_cast<int>(p)});
    }
  }
  std::size_t strong = 0;
  for (const auto& r : records)
    if (r.force_on_j.norm() > mean_force) {
      const Vec3 from = packing.cell().wrap(packing.particles().position[r.i]);
      network.push_back({from, from + r.branch, r.force_on_j.norm(), -1});
      ++strong;
    }
  io::write_vtk_segments(out.file("chains.vtk"), "granpack force chains (maximum-force paths spanning the cell)", chain_segments);
  io::write_vtk_segments(out.file("network.vtk"), "granpack force network (contacts with |F| > <|F|>)", network);
  io::write_lammps_dump(out.file("chains.dump"), packing.cell(), packing.particles(), static_cast<std::int64_t>(packing.step));
  io::write_lammps_bond_data(out.file("chains.data"), packing.cell(), packing.particles(), bonds);
  io::write_text_atomically(out.file("chains.csv"), segments_csv(chain_segments));
  io::write_text_atomically(out.file("network.csv"), segments_csv(network));
  const int dim = packing.dim();
  render(out.file("chains.csv"), out.file("chains.png"), axis, dim, fmt::format("{} spanning maximum-force paths", fc.spanning.size()));
  render(out.file("network.csv"), out.file("network.png"), axis, dim, "contact forces above the mean");
  std::size_t links = 0;
  for (const auto& c : fc.spanning) links += c.contacts.size();
  return {{"axis", std::string(1, "xyz"[axis])}, {"paths", fc.started}, {"spanning", fc.spanning.size()},
          {"contacts_on_paths", links}, {"layer_thickness_reduced", fc.layer_thickness},
          {"network_contacts_above_mean", strong}};
}

void run_analyze(const AnalyzeOptions& o) {
  if (!(o.alpha >= 0.0 && o.alpha <= 1.0)) throw InputError(fmt::format("--alpha {}: must lie in [0, 1]", o.alpha));
  if (!(o.strain > 0.0 && o.strain <= 1e-2)) throw InputError(fmt::format("--strain {}: must lie in (0, 1e-2]", o.strain));
  if (o.points < 2) throw InputError(fmt::format("--points {}: need at least 2", o.points));
  io::LoadedState loaded = io::read_state_file(o.in);
  System& packing = loaded.system;
  const int dim = packing.dim();
  const int axis = o.axis.empty() ? dim - 1 : o.axis[0] - 'x';
  if (axis >= dim)
    throw InputError(fmt::format("--chain-axis {}: the packing is {}D; allowed: {}", o.axis, dim, dim == 2 ? "x, y" : "x, y, z"));
  prime_forces(packing);  // static forces with the stored history
  const std::vector<ContactRecord> records = contact_records(packing);
  const PackingMeasures m = measure_packing(packing, records);
  const EquilibriumVerdict verdict =
      recorded_verdict(packing, m, loaded.record, o.in, o.equilibrium.tolerances);
  // The zeta network is the linear response from fresh springs (F_t = 0).
  const ResponseGate gate =
      o.zeta ? check_response_gate(o.in, verdict, current_unbalanced_force_ratio(moduli_state(packing, 0.0)), o.max_unbalanced,
                                   o.force, "the zeta network uses the static linear response")
             : ResponseGate{};
  const auto t0 = std::chrono::steady_clock::now();
  const ForceDistribution fd = normal_force_distribution(records);
  const Fabric fabric = fabric_tensor(records, dim);

  RunOutput out(o.out, "analyze");
  json summary = measures_json(packing, m);
  json k = json::array(), count = json::array(), f = json::array(), P = json::array();
  std::string grains_csv = "k,count\n", force_csv = "f_over_mean,P\n";
  const auto& hist = m.coordination.contacts_per_grain_histogram;
  for (std::size_t i = 0; i < hist.size(); ++i) {
    k.push_back(i);
    count.push_back(hist[i]);
    grains_csv += fmt::format("{},{}\n", i, hist[i]);
  }
  for (std::size_t i = 0; i < fd.density.size(); ++i) {
    const double centre = (static_cast<double>(i) + 0.5) * fd.bin_width;
    f.push_back(centre);
    P.push_back(fd.density[i]);
    force_csv += fmt::format("{:.6g},{:.10g}\n", centre, fd.density[i]);
  }
  io::write_text_atomically(out.file("contacts_per_grain.csv"), grains_csv);
  io::write_text_atomically(out.file("force_distribution.csv"), force_csv);
  json tensor = json::array();
  for (int r = 0; r < 3; ++r) tensor.push_back({fabric.tensor(r, 0), fabric.tensor(r, 1), fabric.tensor(r, 2)});
  summary.update({{"input", o.in},
                  {"contacts_per_grain", {{"k", k}, {"count", count}}},
                  {"force_distribution", {{"f_over_mean", f}, {"P", P}, {"bin_width", fd.bin_width},
                                          {"mean_force_N", fd.mean_force}, {"overflow", fd.overflow},
                                          {"force", "normal force F_n"}}},
                  {"fabric", {{"tensor", tensor}, {"anisotropy", fabric.anisotropy},
                              {"isotropic_within", fabric.isotropic_within}, {"isotropic", fabric.isotropic()},
                              {"definition", "F = <n n^T> over contacts; anisotropy |dev F| / tr F; tolerance 3 sqrt((1 - 1/D) / N_c)"}}},
                  {"equilibrium", equilibrium_json(verdict)}});
  if (o.zeta) {
    summary.update(response_gate_json(gate));
    summary["zeta"] = analyze_zeta(o, packing, records, m.coordination, out);
  }
  if (o.chains) summary["chains"] = analyze_chains(packing, records, axis, m.mean_contact_force, out);
  summary["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.write_summary(summary);
  fmt::print("analyze: {} grains, Z = {:.4f} (non-rattler {:.4f}), fabric anisotropy {:.3g} (isotropic within {:.3g}){}{} -> {}\n",
             packing.size(), m.coordination.Z, m.coordination.Z_nonrattler, fabric.anisotropy, fabric.isotropic_within,
             o.zeta ? fmt::format(", mu_full = {:.6g} ({})", summary["zeta"]["mu_full"].get<double>(),
                                  summary["zeta"]["transition"].get<std::string>())
                    : "",
             o.chains ? fmt::format(", {} of {} paths span", summary["chains"]["spanning"].get<std::size_t>(),
                                    summary["chains"]["paths"].get<std::size_t>())
                      : "",
             o.out);
  fmt::print("{}\n", verdict_line("analyze", verdict));
  if (gate.forced) fmt::print("analyze: --force: the zeta network measured although {} fail\n", fmt::join(gate.failed_names(), ", "));
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = app.add_subcommand("analyze", "Microstructure of a packing: contacts per grain, P(f/<f>), fabric, zeta-network, force chains (docs/analysis.md)");
  cmd->add_option("--in", o->in, "packing.h5 (for a uniaxially compressed frictional packing, chains (a): prepare --protocol uniaxial)")->required();
  cmd->add_option("--out", o->out, "output directory (summary.json, contacts_per_grain.csv, force_distribution.csv, ...)")->required();
  cmd->add_flag("--zeta", o->zeta, "zeta-network: mu(zeta) and Z(zeta) vs zeta/<F> (Eq. (52)) from the exact linear response -> zeta.csv");
  cmd->add_flag("--chains", o->chains, "force chains: chains.vtk, network.vtk, chains.dump, chains.data, chains.png, network.png");
  cmd->add_option("--chain-axis", o->axis, "axis the chains run along (default z; y in 2D)")->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_option("--alpha", o->alpha, "tangential stiffness scale of the zeta-network response, in [0, 1]");
  cmd->add_option("--strain", o->strain, "shear step d: zeta.csv's dsigma_xy = 2 mu_xy(zeta) d (the response is linear)");
  cmd->add_option("--points", o->points, "number of cut-offs zeta from 0 to the largest force");
  cmd->add_flag("--force", o->force, "run --zeta on a packing without a rigid backbone or out of balance with fresh springs");
  cmd->add_option("--max-unbalanced", o->max_unbalanced,
                  "--zeta: largest force ratio (all grains) accepted of the packing with fresh springs (F_t = 0)");
  o->equilibrium.add_to(*cmd);
  cmd->callback([o] { run_analyze(*o); });
}

}  // namespace granpack::cli
