#include "workflow/modes_job.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "workflow/option_names.h"
#include "workflow/packing_gates.h"
#include "response/linear_response.h"

namespace granpack {

namespace {

ModesOptions modes_options(const ModesRequest& q) {
  ModesOptions o;
  if (q.method == "dense") o.method = ModesMethod::dense;
  else if (q.method == "lanczos") o.method = ModesMethod::lanczos;
  else if (q.method == "automatic") o.method = ModesMethod::automatic;
  else throw InputError(fmt::format("{}: must be 'automatic', 'dense' or 'lanczos'", option_value("method", fmt::format("'{}'", q.method))));
  if (q.count < 1 || q.count > 100000) throw InputError(fmt::format("{}: must lie in [1, 100000]", option_value("count", q.count)));
  if (q.bins < 1 || q.bins > 10000) throw InputError(fmt::format("{}: must lie in [1, 10000]", option_value("bins", q.bins)));
  if (q.alpha && !(*q.alpha >= 0.0 && *q.alpha <= 1.0))
    throw InputError(fmt::format("{}: must lie in [0, 1]", option_value("alpha", *q.alpha)));
  o.count = q.count;
  o.alpha = q.alpha;
  require_springs_name(q.springs);
  return o;
}

}  // namespace

ModesReport modes_report(const System& packing, const ModesRequest& request) {
  ModesOptions options = modes_options(request);
  options.springs = resolve_springs(request.springs, packing, request.alpha ? std::vector<double>{*request.alpha} : std::vector<double>{});
  const int bins = request.bins;
  ModesReport r;
  r.bins = bins;
  LinearResponseOptions lo;
  lo.alpha = options.alpha;
  lo.springs = options.springs;
  const LinearResponse response = linear_response(packing, lo);
  r.modes = vibrational_modes(packing, options);
  r.rho = r.modes.network_mass / r.modes.volume;
  if (response.ok() && response.B_moduli.shear > 0.0) {
    const double M = response.B_moduli.bulk + (packing.dim() == 2 ? 1.0 : 4.0 / 3.0) * response.B_moduli.shear;
    r.debye = DebyeLaw{packing.dim(), r.modes.volume, std::sqrt(M / r.rho), std::sqrt(response.B_moduli.shear / r.rho)};
  }
  r.dos = density_of_states(r.modes, bins);
  r.plateau = plateau_onset(r.modes, bins);
  return r;
}

std::optional<double> debye_density_per_dof(const ModesReport& report, const DosBin& bin) {
  if (!report.debye) return std::nullopt;
  return report.debye->density(0.5 * (bin.omega_low + bin.omega_high)) / static_cast<double>(report.modes.dofs);
}

nlohmann::json modes_json(const ModesReport& report) {
  using json = nlohmann::json;
  const VibrationalModes& modes = report.modes;
  const int dim = modes.dim;
  json j;
  j["units"] = {{"pressure", dim == 2 ? "N/m" : "Pa"}, {"omega", "rad/s"}};
  j["method"] = to_string(modes.method);
  j["whole_spectrum"] = modes.whole_spectrum;
  j["converged"] = modes.converged;
  j["message"] = modes.message;
  j["alpha"] = modes.alpha;
  j["springs"] = to_string(modes.springs);
  if (modes.springs == Springs::own) {
    j["stiffness_antisymmetry"] = modes.stiffness_antisymmetry;
    j["struts_kept"] = modes.struts;
    j["strut_modes"] = modes.strut_modes;
    j["unstable_strut_modes"] = modes.unstable_strut_modes;
    j["strut_modes_largest_omega2_1_s2"] = modes.strut_mode_bound;
    j["spectrum_of"] = "the symmetric part of the tangent (H + H^T)/2: its antisymmetric part moves no eigenvalue to first order";
  }
  j["rotations"] = modes.rotations;
  j["grains"] = modes.grains;
  j["network_grains"] = modes.network_grains;
  j["network_contacts"] = modes.network_contacts;
  j["removed"] = modes.rattlers;
  j["dofs"] = modes.dofs;
  j["modes_computed"] = modes.eigenvalues.size();
  j["zero_modes"] = modes.zero_modes;
  j["expected_zero_modes"] = modes.expected_zero_modes;
  j["unstable_modes"] = modes.unstable_modes;
  j["zero_tolerance_1_s2"] = modes.zero_tolerance;
  j["seconds"] = modes.seconds;
  j["debye"] = report.debye ? json{{"v_p_m_s", report.debye->v_p},
                                   {"v_s_m_s", report.debye->v_s},
                                   {"rho", report.rho},
                                   {"omega_D_rad_s", report.debye->debye_frequency(dim * static_cast<double>(modes.network_grains))}}
                            : json(nullptr);
  const PlateauOnset& plateau = report.plateau;
  j["omega_star"] = {{"omega_rad_s", plateau.omega ? json(*plateau.omega) : json(nullptr)},
                     {"upper_bound", plateau.upper_bound},
                     {"note", plateau.note},
                     {"criterion", fmt::format("peak of D(omega) / omega^{} over {} bins, resolved with 3 or more occupied bins "
                                               "below it",
                                               dim - 1, report.bins)}};
  double mean_pr = 0.0;
  for (Eigen::Index k = 0; k < modes.participation.size(); ++k) mean_pr += modes.participation(k);
  j["mean_participation"] = modes.participation.size() ? mean_pr / static_cast<double>(modes.participation.size()) : 0.0;
  return j;
}

}  // namespace granpack
