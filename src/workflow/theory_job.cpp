#include "workflow/theory_job.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "workflow/option_names.h"
#include "io/state_file.h"
#include "theory/acoustics.h"
#include "theory/corrected_emt.h"
#include "theory/derived_moduli.h"
#include "theory/emt.h"
#include "theory/gap_emt.h"
#include "theory/isotropic.h"
#include "theory/scema.h"
#include "theory/single_particle.h"
#include "theory/synthetic_contacts.h"
#include "theory/validate.h"

namespace granpack {

using nlohmann::json;
namespace th = granpack::theory;

namespace {

// The options with every optional set: the dimension's defaults for what the
// user left unset. The run_* functions read the optionals only after this.
TheoryRequest resolved(TheoryRequest o) {
  o.dim = o.dim.value_or(3);
  if (*o.dim != 2 && *o.dim != 3) throw InputError(fmt::format("{}: must be 2 or 3", option_value("dim", *o.dim)));
  const bool three = *o.dim == 3;
  o.p = o.p.value_or(three ? 1e5 : 20.0);
  o.phi = o.phi.value_or(three ? 0.64 : 0.84);
  o.Z = o.Z.value_or(three ? 6.0 : 4.0);
  o.phi_mass = o.phi_mass.value_or(*o.phi);
  return o;
}

// The options with the packing's material, dimension, p and contact density
// (phi and Z of the non-rattlers; radius sqrt(<R^2>) of the non-rattlers).
TheoryRequest with_packing(const TheoryRequest& given, const TheoryInputs& packing) {
  if (given.dim && *given.dim != packing.dim)
    throw InputError(fmt::format("{}: the packing {} is {}D (the dimension comes from it)", option_value("dim", *given.dim),
                                 given.source, packing.dim));
  TheoryRequest o = given;
  o.mu_g = packing.material.shear_modulus;
  o.nu_g = packing.material.poisson;
  o.rho_g = packing.material.density;
  o.p = packing.pressure;
  o.phi = packing.phi_nonrattler;
  o.phi_mass = packing.phi;
  o.Z = packing.Z_nonrattler;
  o.dim = packing.dim;
  o.radius = packing.radius;
  return resolved(o);
}

// The options a theory runs with: from the packing (--in) or the numbers given.
TheoryRequest options_for(const TheoryRequest& given) {
  return given.packing ? with_packing(given, *given.packing) : resolved(given);
}

th::EmtGeometry geometry_of(const TheoryRequest& o) { return {*o.dim, o.radius}; }

json packing_source(const std::string& path, const TheoryInputs& packing) {
  json j{{"source", path},
         {"dim", packing.dim},
         {"p", packing.pressure},
         {"phi", packing.phi},
         {"phi_nonrattler", packing.phi_nonrattler},
         {"Z_nonrattler", packing.Z_nonrattler},
         {"contact_density_phi_Z", packing.phi_nonrattler * packing.Z_nonrattler},
         {"grains_without_rattlers", packing.grains.size()}};
  if (packing.dim == 2) j["radius_rms"] = packing.radius;
  return j;
}

Material material_of(const TheoryRequest& o) {
  Material m;
  m.shear_modulus = o.mu_g;
  m.poisson = o.nu_g;
  m.density = o.rho_g;
  th::require_material(m);
  return m;
}

json theory_moduli_json(double K, double mu, double phi, double rho_g, int dim) {
  json j{{"K", K}, {"mu", mu}};
  j.update(th::derived_moduli_json(K, mu, dim, phi, rho_g));
  return j;
}

// The grains the single-particle theory runs on: a synthetic contact set, or
// the non-rattler grains of a packing (--in).
struct SingleParticleInput {
  std::vector<th::GrainContacts> grains;
  double volume = 0.0, Z = 0.0;
  json source;
};

SingleParticleInput single_particle_input(const TheoryRequest& o, const Material& m) {
  if (o.packing) return {o.packing->grains, o.packing->volume, o.packing->Z_nonrattler, packing_source(o.source, *o.packing)};
  if (o.grains < 1) throw InputError(fmt::format("{}: must be >= 1", option_value("grains", o.grains)));
  th::ContactDirections dirs;
  if (o.directions == "random")
    dirs = th::ContactDirections::Random;
  else if (o.directions == "spread")
    dirs = th::ContactDirections::Spread;
  else
    throw InputError(fmt::format("{}: must be random or spread", option_value("directions", o.directions)));
  th::SyntheticPacking s = th::synthetic_packing(m, static_cast<std::size_t>(o.grains), o.contacts_per_grain, o.radius, *o.p,
                                                 *o.phi, dirs, o.seed, *o.dim);
  SingleParticleInput in{std::move(s.grains), s.volume, static_cast<double>(o.contacts_per_grain), {}};
  in.source = {{"source", "synthetic"}, {"directions", o.directions}, {"grains", o.grains},
               {"contacts_per_grain", o.contacts_per_grain}, {"seed", o.seed}, {"xi", s.xi}, {"volume", s.volume}};
  return in;
}

}  // namespace

TheoryInputs theory_inputs_of_file(const std::string& path) {
  const io::LoadedState state = io::read_state_file(path);
  try {
    return theory_inputs(state.system, state.record.material);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
}

json emt_report(const TheoryRequest& given) {
  const TheoryRequest o = options_for(given);
  const Material m = material_of(o);
  json out{{"theory", o.corrected ? "corrected-emt" : "emt"}, {"dim", *o.dim}, {"k_n", m.k_n()}, {"k_t", m.k_t()},
           {"units", *o.dim == 3 ? "SI (Pa)" : "SI (2D stress and moduli in Pa m)"}};
  if (o.corrected) {
    th::OffsetPowerLaw Z = *o.dim == 3 ? th::paper_Z_of_p_3d() : th::paper_Z_of_p_2d();
    th::OffsetPowerLaw phi = *o.dim == 3 ? th::paper_phi_of_p_3d() : th::paper_phi_of_p_2d();
    if (o.Zc >= 0) Z.offset = o.Zc;
    if (o.p0 >= 0) Z.scale = o.p0;
    if (o.a >= 0) Z.exponent = o.a;
    if (o.phic >= 0) phi.offset = o.phic;
    if (o.p1 >= 0) phi.scale = o.p1;
    if (o.b >= 0) phi.exponent = o.b;
    const th::CorrectedEmtPoint c = th::corrected_emt(m, Z, phi, o.alpha, *o.p, *o.dim, o.radius);
    out["inputs"] = {{"p", *o.p}, {"alpha", o.alpha}, {"Z_of_p", {{"Z_c", Z.offset}, {"p0", Z.scale}, {"a", Z.exponent}}},
                     {"phi_of_p", {{"phi_c", phi.offset}, {"p1", phi.scale}, {"b", phi.exponent}}}};
    out["Z"] = c.Z;
    out["phi"] = c.phi;
    out["moduli"] = theory_moduli_json(c.bulk, c.shear, c.phi, o.rho_g, *o.dim);  // the fits' phi(p) is the density's too
    out["dlnK_dlnp"] = c.log_slope;
    out["exponent_low_p"] = 1.0 / 3.0;
    out["exponent_high_p"] = th::corrected_emt_high_pressure_exponent(Z.exponent);
    out["crossover_pressure"] = th::corrected_emt_crossover_pressure(Z);
  } else {
    const th::EmtModuli e = th::emt(m, {*o.p, *o.phi, *o.Z, o.alpha}, geometry_of(o));
    out["inputs"] = {{"p", *o.p}, {"phi", *o.phi}, {"Z", *o.Z}, {"alpha", o.alpha}};
    if (*o.dim == 2) out["inputs"]["radius"] = o.radius;
    out["strain"] = e.strain;
    out["moduli"] = theory_moduli_json(e.bulk, e.shear, *o.phi_mass, o.rho_g, *o.dim);
  }
  out["closed_form"] = *o.dim == 3 ? json{{"K_over_mu", th::emt_k_over_mu_3d(o.nu_g, o.alpha)},
                                         {"poisson_alpha_1", th::emt_poisson_3d(o.nu_g)}}
                                  : json{{"K_over_mu", th::emt_k_over_mu_2d(o.nu_g, o.alpha)},
                                         {"poisson_2d_alpha_1", th::emt_poisson_2d(o.nu_g)}};
  if (o.packing) out["packing"] = packing_source(o.source, *o.packing);
  return out;
}

json gap_report(const TheoryRequest& given) {
  const TheoryRequest o = resolved(given);
  const Material m = material_of(o);
  th::require_positive("radius", o.radius, "grain radius, m");
  th::require_non_negative("a1", o.a1, "gap density, 1/m");
  th::GapEmt gap{o.Zc >= 0 ? o.Zc : (*o.dim == 3 ? 6.0 : 4.0), o.a1 * o.radius, *o.phi, o.alpha, geometry_of(o)};
  json out{{"theory", "gap-emt"}, {"dim", *o.dim}, {"k_n", m.k_n()}};
  if (!o.fit.empty()) {
    std::vector<double> p, K;
    for (const auto& [pk, Kk] : o.fit) {
      p.push_back(pk);
      K.push_back(Kk);
    }
    const th::GapFit f = th::fit_gap_a1(m, gap, p, K, gap.a1R > 0 ? gap.a1R : 1.0);
    out["fit"] = {{"a1", f.a1R / o.radius},      {"sigma_a1", f.sigma_a1R / o.radius}, {"a1R", f.a1R},
                  {"chi2_relative", f.chi2},     {"iterations", f.iterations},         {"converged", f.converged}};
    gap.a1R = f.a1R;
  }
  const double eps = th::gap_strain_at_pressure(m, gap, *o.p);
  out["inputs"] = {{"p", *o.p}, {"phi", gap.phi}, {"Z_c", gap.Z_c}, {"a1", gap.a1R / o.radius}, {"radius", o.radius},
                   {"alpha", o.alpha}};
  out["eps"] = eps;
  out["Z"] = th::gap_coordination(gap, eps);
  out["moduli"] = theory_moduli_json(th::gap_bulk(m, gap, eps), th::gap_shear(m, gap, eps), gap.phi, o.rho_g, *o.dim);
  const th::EmtModuli e = th::emt(m, {*o.p, gap.phi, gap.Z_c, o.alpha}, gap.geometry);
  out["emt_at_Z_c"] = {{"K", e.bulk}, {"mu", e.shear}, {"strain", e.strain}};
  return out;
}

json scema_report(const TheoryRequest& given) {
  const TheoryRequest o = options_for(given);
  const Material m = material_of(o);
  th::ContactNumberDistribution d;
  if (!o.packing) {
    if (o.contacts.empty()) throw InputError(option("contacts-per-grain") + ": needs at least one (Z, fraction) pair");
    for (const auto& [z, c] : o.contacts) d.push_back({z, c});
  } else {
    d = th::contact_number_distribution(o.packing->contacts_per_grain);
  }
  const th::ScemaResult r = th::scema_at_pressure(m, d, *o.phi, o.alpha, *o.p, geometry_of(o));
  json classes = json::array();
  for (std::size_t i = 0; i < r.distribution.size(); ++i)
    classes.push_back({{"Z", r.distribution[i].Z}, {"c", r.distribution[i].fraction},
                       {"strain", r.inclusion_strain[i]}});
  const double root = std::sqrt(r.strain);
  json out{{"theory", "sc-ema"},
           {"dim", *o.dim},
           {"inputs", {{"p", *o.p}, {"phi", *o.phi}, {"alpha", o.alpha}}},
           {"mean_Z", r.mean_Z},
           {"strain", r.strain},
           {"pressure", r.pressure},
           {"moduli", theory_moduli_json(r.bulk, r.shear, *o.phi_mass, o.rho_g, *o.dim)},
           {"prefactors_of_sqrt_strain", {{"K", r.bulk / root}, {"mu", r.shear / root},
                                          {"K_emt", r.emt_same_strain.bulk / root},
                                          {"mu_emt", r.emt_same_strain.shear / root}}},
           {"emt_same_strain", {{"K", r.emt_same_strain.bulk}, {"mu", r.emt_same_strain.shear}}},
           {"emt_same_pressure", {{"K", r.emt_same_pressure.bulk}, {"mu", r.emt_same_pressure.shear}}},
           {"classes", classes},
           {"ode_steps", r.ode_steps}};
  if (*o.dim == 2) out["inputs"]["radius"] = o.radius;
  if (o.packing) out["packing"] = packing_source(o.source, *o.packing);
  return out;
}


json single_particle_report(const TheoryRequest& given) {
  const TheoryRequest o = options_for(given);
  const Material m = material_of(o);
  const SingleParticleInput in = single_particle_input(o, m);
  json rows = json::array();
  for (const th::SingleParticleModuli& r : th::single_particle_moduli(in.grains, in.volume, o.alphas, *o.dim)) {
    const th::EmtModuli e = th::emt(m, {*o.p, *o.phi, in.Z, r.alpha}, geometry_of(o));
    rows.push_back({{"alpha", r.alpha},           {"K", r.bulk},
                    {"mu", r.shear},              {"mu_xy", r.shear_xy},
                    {"K_affine", r.bulk_affine},  {"mu_affine", r.shear_affine},
                    {"K_emt", e.bulk},            {"mu_emt", e.shear},
                    {"singular_grains", r.singular_grains}});
  }
  json out{{"theory", "single-particle"}, {"dim", *o.dim}, {"contacts", in.source},
           {"inputs", {{"p", *o.p}, {"phi", *o.phi}, {"radius", o.radius}}}, {"results", rows}};
  return out;
}

json acoustics_report(const TheoryRequest& given) {
  const TheoryRequest o = resolved(given);
  th::require_positive("rho_g", o.rho_g, "grain density, kg/m^3");
  const bool from_moduli = o.K || o.mu, from_speeds = o.vp || o.vs;
  if (from_moduli == from_speeds)
    throw InputError(fmt::format("acoustics: give either {} and {}, or {} and {} (not both, not neither)", option("K"), option("mu"),
                                 option("v-p"), option("v-s")));
  // One of a pair alone: name the one that is missing, not a placeholder value.
  const auto require_pair = [](const std::optional<double>& a, const char* name_a, const std::optional<double>& b, const char* name_b) {
    if (a.has_value() != b.has_value())
      throw InputError(fmt::format("acoustics: {} needs {} as well", option(a ? name_a : name_b), option(a ? name_b : name_a)));
  };
  json out{{"theory", "acoustics"}, {"phi", *o.phi}, {"rho_g", o.rho_g}};
  if (from_moduli) {
    require_pair(o.K, "K", o.mu, "mu");
    const th::SoundSpeeds v = th::sound_speeds(*o.K, *o.mu, *o.phi, o.rho_g);
    out.update({{"K", *o.K}, {"mu", *o.mu}, {"v_p", v.p_wave}, {"v_s", v.s_wave}, {"v_p_over_v_s", v.ratio},
                {"rho", v.density}});
  } else {
    require_pair(o.vp, "v-p", o.vs, "v-s");
    const th::Moduli mm = th::moduli_from_sound_speeds(*o.vp, *o.vs, *o.phi, o.rho_g);
    out.update({{"v_p", *o.vp}, {"v_s", *o.vs}, {"K", mm.bulk}, {"mu", mm.shear}, {"v_p_over_v_s", *o.vp / *o.vs},
                {"rho", *o.phi * o.rho_g}});
  }
  return out;
}

}  // namespace granpack
