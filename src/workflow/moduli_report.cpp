#include "workflow/moduli_report.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "dynamics/integrator.h"
#include "dynamics/time_step.h"
#include "measure/measures_json.h"
#include "measure/packing_fraction.h"
#include "protocol/relaxation.h"
#include "protocol/strain_step.h"

#include "theory/derived_moduli.h"
#include "workflow/option_names.h"

namespace granpack {

using json = nlohmann::json;

namespace {

json directions_json(const Moduli& m) {
  json d = json::object();
  for (const auto& s : m.directions) d[s.name] = s.modulus;
  return d;
}

}  // namespace

json matrix_json(const VoigtMatrix& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(M(i, j));
    rows.push_back(row);
  }
  return rows;
}

// K, mu and what follows from them (theory/derived_moduli.h), the affine
// moduli and the directional moduli.
json moduli_json(const Moduli& relaxed, const Moduli& affine, int dim, double phi, double rho_g) {
  json j{{"K", relaxed.bulk}, {"mu", relaxed.shear}, {"K_affine", affine.bulk}, {"mu_affine", affine.shear},
         {"K_over_mu_affine", affine.bulk / affine.shear}, {"min_shear", relaxed.min_shear},
         {"has_negative_modulus", relaxed.has_negative || affine.has_negative},
         {"directions", directions_json(relaxed)}, {"directions_affine", directions_json(affine)}};
  j.update(theory::derived_moduli_json(relaxed.bulk, relaxed.shear, dim, phi, rho_g));
  return j;
}

json dynamic_json(const ElasticModuli& e, double phi, double rho_g, double wall) {
  const AmplitudeResult& h = e.main();
  json j = moduli_json(h.relaxed, h.affine, e.dim, phi, rho_g);
  json tests = json::array(), sweep = json::array();
  for (const auto& t : h.tests)
    tests.push_back({{"name", t.name}, {"plus", t.plus}, {"minus", t.minus}, {"mean", t.mean}, {"affine", t.affine},
                     {"converged", t.converged}, {"steps", t.steps}, {"force_ratio", t.force_ratio},
                     {"torque_ratio", t.torque_ratio}, {"mobilised_before", t.mobilised_before},
                     {"mobilised_plus", t.mobilised_plus}, {"mobilised_minus", t.mobilised_minus}});
  for (const auto& a : e.amplitudes)
    sweep.push_back({{"strain", a.strain}, {"K", a.relaxed.bulk}, {"mu", a.relaxed.shear}, {"K_plus", a.plus.bulk},
                     {"K_minus", a.minus.bulk}, {"mu_plus", a.plus.shear}, {"mu_minus", a.minus.shear},
                     {"K_affine", a.affine.bulk}, {"mu_affine", a.affine.shear},
                     {"plus_minus_difference", a.plus_minus_difference}, {"converged", a.converged}});
  j.update({{"alpha", e.alpha}, {"strain", h.strain}, {"K_plus", h.plus.bulk}, {"K_minus", h.minus.bulk},
            {"mu_plus", h.plus.shear}, {"mu_minus", h.minus.shear}, {"tests", tests}, {"B", matrix_json(h.B)},
            {"B_affine", matrix_json(h.B_affine)}, {"by_strain", sweep}, {"linear_window", e.linear_window},
            {"reference_pressure", e.pressure}, {"converged", e.converged},
            {"settle", {{"converged", e.settled}, {"steps", e.settle_steps}, {"tolerance", e.settle_tolerance}}},
            {"wall_s", wall}});
  return j;
}

json linear_json(const LinearResponse& r, double phi, double rho_g, double wall) {
  json j = moduli_json(r.B_moduli, r.B_affine_moduli, r.dim, phi, rho_g);
  j.update({{"alpha", r.alpha}, {"status", to_string(r.status)}, {"message", r.message}, {"C", matrix_json(r.C)},
            {"C_affine", matrix_json(r.C_affine)}, {"B", matrix_json(r.B)}, {"B_affine", matrix_json(r.B_affine)},
            {"K_C", r.C_moduli.bulk}, {"mu_C", r.C_moduli.shear}, {"network_grains", r.network_grains},
            {"rattlers", r.rattlers}, {"rolling_removed", r.rolling_removed}, {"dofs", r.dofs},
            {"relative_residual", r.relative_residual}, {"solver", r.solver},
            {"pivot_ratio", r.solver == "conjugate_gradient" ? json(nullptr) : json(r.pivot_ratio)},
            {"cg_iterations", r.cg_iterations},
            {"negative_pivots", r.negative_pivots}, {"zero_pivots", r.zero_pivots},
            {"unbalanced_force_ratio", r.unbalanced_force_ratio}, {"springs", to_string(r.springs)}, {"wall_s", wall}});
  if (r.springs == Springs::own) {
    // No energy: C is not defined; B is the stress change itself and need not keep major symmetry.
    j.update({{"torque_ratio", r.torque_ratio},
              {"struts_kept", r.rolling_regularised},
              {"stiffness_antisymmetry", r.stiffness_antisymmetry},
              {"B_antisymmetry", r.B_antisymmetry},
              {"contacts", r.network_contacts},
              {"mobilised_contacts", r.mobilised_contacts},
              {"mobilised_fraction", r.network_contacts > 0 ? static_cast<double>(r.mobilised_contacts) /
                                                                    static_cast<double>(r.network_contacts)
                                                              : 0.0},
              {"coulomb_limit", "mobilised contacts stick in K, mu and B; under 'sliding' they slide (the loading branch "
                                "of the Coulomb cap)"}});
    if (r.B_sliding.size() > 0) {
      json sliding = moduli_json(r.B_sliding_moduli, r.B_affine_moduli, r.dim, phi, rho_g);
      sliding["B"] = matrix_json(r.B_sliding);
      sliding["message"] = r.sliding_message;
      j["sliding"] = sliding;
    }
  }
  return j;
}

json difference_json(const json& dynamic, const json& linear) {
  json d = json::object();
  for (const char* key : {"K", "mu", "K_affine", "mu_affine"}) {
    const json& a = dynamic[key];
    const json& b = linear[key];
    d[key] = a.is_number() && b.is_number() ? json((a.get<double>() - b.get<double>()) / std::abs(b.get<double>())) : json();
  }
  return d;
}

json polish_json(const RestPolish& p, const std::string& skipped) {
  return {{"applied", p.applies && skipped.empty()},
          {"skipped", skipped.empty() ? json() : json(skipped)},
          {"converged", p.converged},
          {"diagnosis", p.diagnosis},
          {"force_ratio_before", p.force_ratio_before},
          {"force_ratio_after", p.force_ratio_after},
          {"pressure_before", p.pressure_before},
          {"pressure_after", p.pressure_after},
          {"pressure_change", (p.pressure_after - p.pressure_before) / p.pressure_before},
          {"round_off_floor", p.round_off_floor},
          {"newton_iterations", p.newton_iterations},
          {"fire_iterations", p.fire_iterations},
          {"wall_s", p.seconds}};
}

ModuliStart start_moduli(System& packing, const io::RunRecord& record, const std::string& file, const ModuliStartSettings& s) {
  if (!(s.max_unbalanced > 0.0))
    throw InputError(fmt::format("{}: must be > 0", option_value("max-unbalanced", s.max_unbalanced)));
  prime_forces(packing);  // static forces with the stored history, as forces and analyze judge them
  ModuliStart m;
  m.measures = measure_packing(packing);
  m.verdict = recorded_verdict(packing, m.measures, record, file, s.tolerances);
  // The state the moduli start from must balance: with fresh springs (F_t = 0), or as it is (its own).
  m.gate = check_response_gate(file, packing, m.verdict, s.own_springs, s.max_unbalanced, s.force,
                               "the moduli need a rigid, balanced network",
                               fmt::format("measure it with its own springs ({}, the default for it)",
                                           option_value("springs", "own")));
  const Material& material = record.material;
  m.time_step = record.time_step > 0.0 ? record.time_step : paper_time_step(0.1, packing.particles().min_radius(), material);
  m.polish_skipped = s.no_polish ? s.no_polish_name : !m.verdict.has_backbone ? "no rigid backbone" : "";
  if (s.linear) {
    RestPolishSettings ps;
    ps.time_step = m.time_step;
    m.polish = m.polish_skipped.empty() ? polish_to_rest(packing, ps) : rest_as_given(packing, ps);
  }
  m.phi = packing_fraction(packing);
  m.grain_density = material.density;
  return m;
}

json moduli_summary_head(const System& packing, const ModuliStart& start, const std::string& file, const std::string& method,
                         const std::vector<double>& alphas) {
  const int dim = packing.dim();
  json j{{"input", file}, {"N", packing.size()}, {"dim", dim}, {"phi", start.phi},
         {"p", start.gate.own_springs ? start.measures.pressure : moduli_state(packing, 0.0).last_forces().pressure(dim)},
         {"method", method}, {"alphas", alphas},
         {"equilibrium", equilibrium_json(start.verdict)}, {"time_step_s", start.time_step},
         {"units", {{"moduli", dim == 2 ? "N/m" : "Pa"}, {"v_p", "m/s"}, {"v_s", "m/s"},
                    {"convention", "tension-positive stress-strain (B) moduli; Voigt xx yy zz yz xz xy"}}}};
  j.update(response_gate_json(start.gate));
  if (start.polish) j["polish"] = polish_json(*start.polish, start.polish_skipped);
  return j;
}

std::optional<std::string> polish_failure(const ModuliStart& start) {
  const std::optional<RestPolish>& p = start.polish;
  if (!p || !p->applies || !start.polish_skipped.empty() || p->converged) return std::nullopt;
  return fmt::format("the packing did not come to rest at fixed cell ({}); the linear response answers for a state with force "
                     "ratio {:.3g}",
                     p->diagnosis, p->force_ratio_after);
}

}  // namespace granpack
