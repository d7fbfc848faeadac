#include "workflow/analyze_job.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/error.h"
#include "workflow/option_names.h"
#include "dynamics/integrator.h"
#include "measure/contacts.h"
#include "measure/fabric.h"
#include "measure/force_chains.h"
#include "measure/force_distribution.h"
#include "measure/measures_json.h"
#include "measure/recorded_verdict.h"
#include "measure/zeta_network.h"
#include "protocol/relaxation.h"
#include "protocol/strain_step.h"
#include "response/contact_moduli.h"

namespace granpack {

namespace {

using nlohmann::json;

// The largest rise of mu(zeta) / mu_full within a window of zeta / <F> of
// this width decides "percolation-like" (Radjai et al.: the modulus appears
// at once when the strong forces join) against "continuous" (the paper, 3D).
constexpr double kRiseWindow = 0.1;
constexpr double kJumpFraction = 0.5;

double max_rise(const std::vector<ZetaRow>& rows, double full) {
  double rise = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (std::size_t l = k + 1; l < rows.size() && rows[l].zeta_over_mean_force - rows[k].zeta_over_mean_force <= kRiseWindow;
         ++l)
      rise = std::max(rise, (rows[l].mu - rows[k].mu) / full);
  return rise;
}

double simple_xy(const Moduli& m) {
  for (const auto& d : m.directions)
    if (d.name == "simple xy") return d.modulus;
  throw std::logic_error("moduli without the simple xy direction");
}

json zeta_network_json(const AnalyzeRequest& o, const System& packing, const std::vector<ContactRecord>& records,
                       const Coordination& coord, const std::string& file, std::vector<ZetaRow>& rows) {
  LinearResponseOptions lo;
  lo.alpha = o.alpha;
  lo.keep_relaxation = true;
  const LinearResponse r = linear_response(packing, lo);
  if (!r.ok())
    throw PhysicsError(fmt::format("zeta network: the linear response of {} failed ({}): {}", file, to_string(r.status), r.message));
  const std::vector<VoigtMatrix> b = contact_moduli(packing, records, r);
  const ZetaNetwork z = zeta_network(records, b, coord, zeta_cutoffs(records, o.points));
  const int dim = packing.dim();
  for (const ZetaPoint& p : z.points) {
    const Moduli m = moduli_of(p.sum, dim);
    const double xy = simple_xy(m);
    rows.push_back({p.zeta_over_mean, p.Z, m.shear, xy, p.contacts, 2.0 * xy * o.strain});
  }
  const Moduli full = moduli_of(z.points.back().sum, dim);
  const double rise = max_rise(rows, full.shear);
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

json chains_json(const System& packing, const std::vector<ContactRecord>& records, int axis, double mean_force,
                 ChainNetwork& net) {
  const ForceChains fc = force_chains(packing, records, {axis, 0.0});
  net.axis = axis;
  std::size_t links = 0;
  for (std::size_t p = 0; p < fc.spanning.size(); ++p) {
    const ForceChain& c = fc.spanning[p];
    const std::vector<Vec3> x = chain_positions(packing, records, c);
    for (std::size_t k = 0; k < c.contacts.size(); ++k) {
      net.chains.push_back({x[k], x[k + 1], records[c.contacts[k]].force_on_j.norm(), static_cast<int>(p)});
      net.bonds.push_back({c.grains[k], c.grains[k + 1], static_cast<int>(p)});
    }
    links += c.contacts.size();
  }
  for (const auto& r : records)
    if (r.force_on_j.norm() > mean_force) {
      const Vec3 from = packing.cell().wrap(packing.particles().position[r.i]);
      net.network.push_back({from, from + r.branch, r.force_on_j.norm(), -1});
    }
  return {{"axis", std::string(1, "xyz"[axis])}, {"paths", fc.started}, {"spanning", fc.spanning.size()},
          {"contacts_on_paths", links}, {"layer_thickness_reduced", fc.layer_thickness},
          {"network_contacts_above_mean", net.network.size()}};
}

void validate(const AnalyzeRequest& o, int dim) {
  if (!(o.alpha >= 0.0 && o.alpha <= 1.0)) throw InputError(fmt::format("{}: must lie in [0, 1]", option_value("alpha", o.alpha)));
  if (!(o.strain > 0.0 && o.strain <= 1e-2))
    throw InputError(fmt::format("{}: must lie in (0, 1e-2]", option_value("strain", o.strain)));
  if (o.points < 2) throw InputError(fmt::format("{}: need at least 2", option_value("points", o.points)));
  if (!(o.max_unbalanced > 0.0))
    throw InputError(fmt::format("{}: must be > 0", option_value("max-unbalanced", o.max_unbalanced)));
  const std::string allowed = dim == 2 ? "x, y" : "x, y, z";
  if (!o.chain_axis.empty() && (o.chain_axis.size() != 1 || o.chain_axis[0] < 'x' || o.chain_axis[0] >= 'x' + dim))
    throw InputError(
        fmt::format("{}: the packing is {}D; allowed: {}", option_value("chain-axis", o.chain_axis), dim, allowed));
}

}  // namespace

PackingAnalysis analyze_packing(System& packing, const io::RunRecord& record, const std::string& file,
                                const AnalyzeRequest& o) {
  const int dim = packing.dim();
  validate(o, dim);
  const int axis = o.chain_axis.empty() ? dim - 1 : o.chain_axis[0] - 'x';
  prime_forces(packing);  // static forces with the stored history
  const std::vector<ContactRecord> records = contact_records(packing);
  const PackingMeasures m = measure_packing(packing, records);
  PackingAnalysis a;
  a.verdict = recorded_verdict(packing, m, record, file, o.tolerances);
  // The zeta network is the linear response from fresh springs (F_t = 0).
  if (o.zeta)
    a.gate = check_response_gate(file, packing, a.verdict, false, o.max_unbalanced, o.force,
                                 "the zeta network uses the static linear response",
                                 "the zeta-network is the paper's construction on fresh springs (Eq. (52)); `granpack "
                                 "moduli` measures such a packing with its own springs");
  const ForceDistribution fd = normal_force_distribution(records);
  const Fabric fabric = fabric_tensor(records, dim);
  json k = json::array(), count = json::array(), f = json::array(), P = json::array();
  const auto& hist = m.coordination.contacts_per_grain_histogram;
  for (std::size_t i = 0; i < hist.size(); ++i) {
    k.push_back(i);
    count.push_back(hist[i]);
  }
  for (std::size_t i = 0; i < fd.density.size(); ++i) {
    f.push_back((static_cast<double>(i) + 0.5) * fd.bin_width);
    P.push_back(fd.density[i]);
  }
  json tensor = json::array();
  for (int r = 0; r < 3; ++r) tensor.push_back({fabric.tensor(r, 0), fabric.tensor(r, 1), fabric.tensor(r, 2)});
  a.summary = measures_json(packing, m);
  a.summary.update(
      {{"input", file},
       {"contacts_per_grain", {{"k", k}, {"count", count}}},
       {"force_distribution", {{"f_over_mean", f}, {"P", P}, {"bin_width", fd.bin_width}, {"mean_force_N", fd.mean_force},
                               {"overflow", fd.overflow}, {"force", "normal force F_n"}}},
       {"fabric", {{"tensor", tensor}, {"anisotropy", fabric.anisotropy}, {"isotropic_within", fabric.isotropic_within},
                   {"isotropic", fabric.isotropic()},
                   {"definition", "F = <n n^T> over contacts; anisotropy |dev F| / tr F; tolerance 3 sqrt((1 - 1/D) / N_c)"}}},
       {"equilibrium", equilibrium_json(a.verdict)}});
  if (o.zeta) {
    a.summary.update(response_gate_json(a.gate));
    a.summary["zeta"] = zeta_network_json(o, packing, records, m.coordination, file, a.zeta);
  }
  if (o.chains) a.summary["chains"] = chains_json(packing, records, axis, m.mean_contact_force, a.chains.emplace());
  return a;
}

}  // namespace granpack
