// granpack theory emt|gap|scema|single-particle|acoustics: the theories of
// the paper from plain numbers, as JSON on stdout (src/theory, docs/theory.md).
// Every value is checked by the theory functions, which throw InputError
// naming the parameter, its value and the allowed range (exit 2).
// `--in packing.h5` (emt, scema, single-particle) takes the material, the
// dimension, p, the contact density phi_nr Z_nr and the contacts from a
// packing instead (measure/theory_inputs.h). Defaults that depend on the
// dimension (p, phi, Z, Z_c) are set once it is known (resolved()).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/error.h"
#include "io/state_file.h"
#include "measure/theory_inputs.h"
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

namespace granpack::cli {

namespace {

using nlohmann::json;
namespace th = granpack::theory;

struct TheoryOptions {
  double mu_g = 29e9, nu_g = 0.2, rho_g = 2600.0;
  // Unset: the dimension's default (3D: 1e5 Pa, 0.64, 6; 2D: 20 Pa m, the
  // line pressure of 1e5 Pa on grains of 2R = 0.2 mm, 0.84, 4).
  std::optional<double> p, phi, Z;
  double alpha = 1.0, radius = 1e-4;
  std::optional<int> dim;          // unset: 3, or the packing's with --in
  std::optional<double> phi_mass;  // the phi of rho = phi rho_g (sound speeds); unset: phi
  bool corrected = false;
  double Zc = -1, p0 = -1, a = -1, phic = -1, p1 = -1, b = -1;  // < 0: the paper's fits
  double a1 = 0.0;
  std::string fit, contacts = "6:1";
  int grains = 1000, contacts_per_grain = 6;
  std::string directions = "random";
  unsigned long long seed = 1;
  std::vector<double> alphas{0.0, 0.25, 0.5, 0.75, 1.0};
  double K = -1, mu = -1, vp = -1, vs = -1;
  std::string in;  // packing.h5: overrides the material, p, phi, Z and the contacts
};

// The options with every optional set: the dimension's defaults for what the
// user left unset. The run_* functions read the optionals only after this.
TheoryOptions resolved(TheoryOptions o) {
  o.dim = o.dim.value_or(3);
  if (*o.dim != 2 && *o.dim != 3) throw InputError(fmt::format("--dim = {}: must be 2 or 3", *o.dim));
  const bool three = *o.dim == 3;
  o.p = o.p.value_or(three ? 1e5 : 20.0);
  o.phi = o.phi.value_or(three ? 0.64 : 0.84);
  o.Z = o.Z.value_or(three ? 6.0 : 4.0);
  o.phi_mass = o.phi_mass.value_or(*o.phi);
  return o;
}

// The options with the packing's material, dimension, p and contact density
// (phi and Z of the non-rattlers; radius sqrt(<R^2>) of the non-rattlers).
TheoryOptions with_packing(const TheoryOptions& given, const TheoryInputs& packing) {
  if (given.dim && *given.dim != packing.dim)
    throw InputError(fmt::format("--dim = {}: the packing {} is {}D (the dimension comes from it)", *given.dim,
                                 given.in, packing.dim));
  TheoryOptions o = given;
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
TheoryOptions options_for(const TheoryOptions& given, const TheoryInputs& packing) {
  return given.in.empty() ? resolved(given) : with_packing(given, packing);
}

th::EmtGeometry geometry_of(const TheoryOptions& o) { return {*o.dim, o.radius}; }

TheoryInputs packing_for_theory(const std::string& path) {
  const io::LoadedState state = io::read_state_file(path);
  try {
    return theory_inputs(state.system, state.record.material);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
}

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

Material material_of(const TheoryOptions& o) {
  Material m;
  m.shear_modulus = o.mu_g;
  m.poisson = o.nu_g;
  m.density = o.rho_g;
  th::require_material(m);
  return m;
}

void add_material(CLI::App* c, TheoryOptions& o) {
  c->add_option("--mu-g", o.mu_g, "grain shear modulus mu_g [Pa], > 0")->capture_default_str();
  c->add_option("--nu-g", o.nu_g, "grain Poisson ratio nu_g, in (-1, 0.5)")->capture_default_str();
  c->add_option("--rho-g", o.rho_g, "grain density rho_g [kg/m^3], > 0")->capture_default_str();
}

// "a:b,c:d" -> {(a, b), (c, d)}; InputError naming the option otherwise.
std::vector<std::pair<double, double>> parse_pairs(const std::string& option, const std::string& text) {
  std::vector<std::pair<double, double>> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      std::size_t used = 0;
      const double x = std::stod(item.substr(0, colon), &used);
      const std::string rest = item.substr(colon + 1);
      const double y = std::stod(rest, &used);
      if (used != rest.size()) throw std::invalid_argument("trailing text");
      out.emplace_back(x, y);
    } catch (const std::exception&) {
      throw InputError(fmt::format("{} = '{}': entry '{}' is not of the form number:number", option, text, item));
    }
  }
  if (out.empty()) throw InputError(fmt::format("{} = '{}': needs at least one number:number entry", option, text));
  return out;
}

json moduli_json(double K, double mu, double phi, double rho_g, int dim) {
  json j{{"K", K}, {"mu", mu}};
  j.update(th::derived_moduli_json(K, mu, dim, phi, rho_g));
  return j;
}

void run_emt(const TheoryOptions& given) {
  const TheoryInputs packing = given.in.empty() ? TheoryInputs{} : packing_for_theory(given.in);
  const TheoryOptions o = options_for(given, packing);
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
    out["moduli"] = moduli_json(c.bulk, c.shear, c.phi, o.rho_g, *o.dim);  // the fits' phi(p) is the density's too
    out["dlnK_dlnp"] = c.log_slope;
    out["exponent_low_p"] = 1.0 / 3.0;
    out["exponent_high_p"] = th::corrected_emt_high_pressure_exponent(Z.exponent);
    out["crossover_pressure"] = th::corrected_emt_crossover_pressure(Z);
  } else {
    const th::EmtModuli e = th::emt(m, {*o.p, *o.phi, *o.Z, o.alpha}, geometry_of(o));
    out["inputs"] = {{"p", *o.p}, {"phi", *o.phi}, {"Z", *o.Z}, {"alpha", o.alpha}};
    if (*o.dim == 2) out["inputs"]["radius"] = o.radius;
    out["strain"] = e.strain;
    out["moduli"] = moduli_json(e.bulk, e.shear, *o.phi_mass, o.rho_g, *o.dim);
  }
  out["closed_form"] = *o.dim == 3 ? json{{"K_over_mu", th::emt_k_over_mu_3d(o.nu_g, o.alpha)},
                                         {"poisson_alpha_1", th::emt_poisson_3d(o.nu_g)}}
                                  : json{{"K_over_mu", th::emt_k_over_mu_2d(o.nu_g, o.alpha)},
                                         {"poisson_2d_alpha_1", th::emt_poisson_2d(o.nu_g)}};
  if (!o.in.empty()) out["packing"] = packing_source(o.in, packing);
  std::puts(out.dump(2).c_str());
}

void run_gap(const TheoryOptions& given) {
  const TheoryOptions o = resolved(given);
  const Material m = material_of(o);
  th::require_positive("radius", o.radius, "grain radius, m");
  th::require_non_negative("a1", o.a1, "gap density, 1/m");
  th::GapEmt gap{o.Zc >= 0 ? o.Zc : (*o.dim == 3 ? 6.0 : 4.0), o.a1 * o.radius, *o.phi, o.alpha, geometry_of(o)};
  json out{{"theory", "gap-emt"}, {"dim", *o.dim}, {"k_n", m.k_n()}};
  if (!o.fit.empty()) {
    std::vector<double> p, K;
    for (const auto& [pk, Kk] : parse_pairs("--fit", o.fit)) {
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
  out["moduli"] = moduli_json(th::gap_bulk(m, gap, eps), th::gap_shear(m, gap, eps), gap.phi, o.rho_g, *o.dim);
  const th::EmtModuli e = th::emt(m, {*o.p, gap.phi, gap.Z_c, o.alpha}, gap.geometry);
  out["emt_at_Z_c"] = {{"K", e.bulk}, {"mu", e.shear}, {"strain", e.strain}};
  std::puts(out.dump(2).c_str());
}

void run_scema(const TheoryOptions& given) {
  const TheoryInputs packing = given.in.empty() ? TheoryInputs{} : packing_for_theory(given.in);
  const TheoryOptions o = options_for(given, packing);
  const Material m = material_of(o);
  th::ContactNumberDistribution d;
  if (o.in.empty())
    for (const auto& [z, c] : parse_pairs("--contacts-per-grain", o.contacts)) d.push_back({z, c});
  else
    d = th::contact_number_distribution(packing.contacts_per_grain);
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
           {"moduli", moduli_json(r.bulk, r.shear, *o.phi_mass, o.rho_g, *o.dim)},
           {"prefactors_of_sqrt_strain", {{"K", r.bulk / root}, {"mu", r.shear / root},
                                          {"K_emt", r.emt_same_strain.bulk / root},
                                          {"mu_emt", r.emt_same_strain.shear / root}}},
           {"emt_same_strain", {{"K", r.emt_same_strain.bulk}, {"mu", r.emt_same_strain.shear}}},
           {"emt_same_pressure", {{"K", r.emt_same_pressure.bulk}, {"mu", r.emt_same_pressure.shear}}},
           {"classes", classes},
           {"ode_steps", r.ode_steps}};
  if (*o.dim == 2) out["inputs"]["radius"] = o.radius;
  if (!o.in.empty()) out["packing"] = packing_source(o.in, packing);
  std::puts(out.dump(2).c_str());
}

// The grains the single-particle theory runs on: a synthetic contact set, or
// the non-rattler grains of a packing (--in).
struct SingleParticleInput {
  std::vector<th::GrainContacts> grains;
  double volume = 0.0, Z = 0.0;
  json source;
};

SingleParticleInput single_particle_input(const TheoryOptions& o, const Material& m, TheoryInputs packing) {
  if (!o.in.empty()) {
    json source = packing_source(o.in, packing);
    return {std::move(packing.grains), packing.volume, packing.Z_nonrattler, std::move(source)};
  }
  if (o.grains < 1) throw InputError(fmt::format("--grains = {}: must be >= 1", o.grains));
  th::ContactDirections dirs;
  if (o.directions == "random")
    dirs = th::ContactDirections::Random;
  else if (o.directions == "spread")
    dirs = th::ContactDirections::Spread;
  else
    throw InputError(fmt::format("--directions = '{}': must be random or spread", o.directions));
  th::SyntheticPacking s = th::synthetic_packing(m, static_cast<std::size_t>(o.grains), o.contacts_per_grain, o.radius, *o.p,
                                                 *o.phi, dirs, o.seed, *o.dim);
  SingleParticleInput in{std::move(s.grains), s.volume, static_cast<double>(o.contacts_per_grain), {}};
  in.source = {{"source", "synthetic"}, {"directions", o.directions}, {"grains", o.grains},
               {"contacts_per_grain", o.contacts_per_grain}, {"seed", o.seed}, {"xi", s.xi}, {"volume", s.volume}};
  return in;
}

void run_single_particle(const TheoryOptions& given) {
  TheoryInputs packing = given.in.empty() ? TheoryInputs{} : packing_for_theory(given.in);
  const TheoryOptions o = options_for(given, packing);
  const Material m = material_of(o);
  const SingleParticleInput in = single_particle_input(o, m, std::move(packing));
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
  std::puts(out.dump(2).c_str());
}

void run_acoustics(const TheoryOptions& given) {
  const TheoryOptions o = resolved(given);
  th::require_positive("rho_g", o.rho_g, "grain density, kg/m^3");
  const bool from_moduli = o.K >= 0 || o.mu >= 0, from_speeds = o.vp >= 0 || o.vs >= 0;
  if (from_moduli == from_speeds)
    throw InputError("acoustics: give either --K and --mu, or --v-p and --v-s (not both, not neither)");
  json out{{"theory", "acoustics"}, {"phi", *o.phi}, {"rho_g", o.rho_g}};
  if (from_moduli) {
    const th::SoundSpeeds v = th::sound_speeds(o.K, o.mu, *o.phi, o.rho_g);
    out.update({{"K", o.K}, {"mu", o.mu}, {"v_p", v.p_wave}, {"v_s", v.s_wave}, {"v_p_over_v_s", v.ratio},
                {"rho", v.density}});
  } else {
    const th::Moduli mm = th::moduli_from_sound_speeds(o.vp, o.vs, *o.phi, o.rho_g);
    out.update({{"v_p", o.vp}, {"v_s", o.vs}, {"K", mm.bulk}, {"mu", mm.shear}, {"v_p_over_v_s", o.vp / o.vs},
                {"rho", *o.phi * o.rho_g}});
  }
  std::puts(out.dump(2).c_str());
}

void add_state(CLI::App* c, TheoryOptions& o) {
  c->add_option("--p", o.p, "confining pressure p [Pa] (2D: [Pa m]), > 0 (default 1e5 Pa; 2D 20 Pa m)");
  c->add_option("--phi", o.phi,
                "volume (2D: area) fraction phi of the load-bearing grains, in (0, 1) (default 0.64; 2D 0.84)");
  c->add_option("--alpha", o.alpha, "tangential stiffness scale alpha (k_t -> alpha k_t), >= 0")->capture_default_str();
}

void add_dimension(CLI::App* c, TheoryOptions& o) {
  c->add_option("--dim", o.dim, "dimension, 3 or 2 (spheres with centres in a plane); default 3, or the packing's");
  c->add_option("--radius", o.radius, "grain radius R [m], > 0 (2D; with --in: sqrt(<R^2>) of the non-rattlers)")
      ->capture_default_str();
}

}  // namespace

void add_theory_command(CLI::App& app) {
  auto opts = std::make_shared<TheoryOptions>();
  TheoryOptions& o = *opts;
  auto* cmd = app.add_subcommand("theory", "Theories of the paper (EMT, gap EMT, sc-EMA, single-particle), JSON on stdout");
  cmd->require_subcommand(1);

  auto* emt = cmd->add_subcommand("emt", "EMT, Eqs. (12), (14) (3D) or the 2D form; --corrected uses Z(p), phi(p)");
  add_state(emt, o);
  add_material(emt, o);
  emt->add_option("--Z", o.Z, "mean contacts per load-bearing grain Z, > 0 (default 6; 2D 4)");
  add_dimension(emt, o);
  emt->add_flag("--corrected", o.corrected, "corrected EMT with Z(p) = Z_c + (p/p0)^a, phi(p) = phi_c + (p/p1)^b");
  emt->add_option("--Zc", o.Zc, "Z_c of Z(p) (default: the paper's fit)");
  emt->add_option("--p0", o.p0, "p0 of Z(p) [Pa] (default: the paper's fit)");
  emt->add_option("--a", o.a, "exponent a of Z(p) (default: the paper's fit)");
  emt->add_option("--phic", o.phic, "phi_c of phi(p) (default: the paper's fit)");
  emt->add_option("--p1", o.p1, "p1 of phi(p) [Pa] (default: the paper's fit)");
  emt->add_option("--b", o.b, "exponent b of phi(p) (default: the paper's fit)");
  emt->add_option("--in", o.in, "packing.h5: take the material, dimension, p, phi and Z of the non-rattlers from it");
  emt->callback([opts] { run_emt(*opts); });

  auto* gap = cmd->add_subcommand("gap", "gap-distribution EMT, Eqs. (35), (36), (37); --fit fits a_1 to K(p)");
  add_state(gap, o);
  add_material(gap, o);
  gap->add_option("--Zc", o.Zc, "contacts per grain at p -> 0, Z_c > 0 (default 6; 2D 4)");
  gap->add_option("--a1", o.a1, "gap density a_1 [1/m] per unit half-gap, >= 0")->capture_default_str();
  gap->add_option("--dim", o.dim, "dimension, 3 or 2 (spheres with centres in a plane); default 3");
  gap->add_option("--radius", o.radius, "grain radius R [m], > 0")->capture_default_str();
  gap->add_option("--fit", o.fit, "measured bulk moduli 'p1:K1,p2:K2,...' [Pa:Pa] to fit a_1 to");
  gap->callback([opts] { run_gap(*opts); });

  auto* scema = cmd->add_subcommand("scema", "sc-EMA over the contacts per grain, Eqs. (39), (40), (41), (43), (44)");
  add_state(scema, o);
  add_material(scema, o);
  scema->add_option("--contacts-per-grain", o.contacts, "distribution 'Z1:c1,Z2:c2,...' (fractions are normalised)")
      ->capture_default_str();
  add_dimension(scema, o);
  scema->add_option("--in", o.in,
                    "packing.h5: take the material, dimension, p, phi and contacts per grain of the non-rattlers from it");
  scema->callback([opts] { run_scema(*opts); });

  auto* sp = cmd->add_subcommand("single-particle", "single-particle relaxation, Eqs. (53)-(60), on a synthetic contact set");
  add_state(sp, o);
  add_material(sp, o);
  sp->remove_option(sp->get_option("--alpha"));
  sp->add_option("--alpha", o.alphas, "values of alpha, >= 0")->capture_default_str();
  sp->add_option("--Z", o.contacts_per_grain, "contacts per synthetic grain, >= 1")->capture_default_str();
  sp->add_option("--grains", o.grains, "number of synthetic grains, >= 1")->capture_default_str();
  sp->add_option("--directions", o.directions, "random (disordered) or spread (near isotropic)")->capture_default_str();
  sp->add_option("--seed", o.seed, "random seed")->capture_default_str();
  add_dimension(sp, o);
  sp->add_option("--in", o.in, "packing.h5: run on its non-rattler grains and their contacts (dimension: the packing's)");
  sp->callback([opts] { run_single_particle(*opts); });

  auto* ac = cmd->add_subcommand("acoustics", "v_p, v_s from K, mu (Eqs. (1), (2)) or K, mu from v_p, v_s");
  ac->add_option("--phi", o.phi, "volume fraction phi of all grains (rho = phi rho_g), in (0, 1) (default 0.64)");
  ac->add_option("--rho-g", o.rho_g, "grain density rho_g [kg/m^3], > 0")->capture_default_str();
  ac->add_option("--K", o.K, "bulk modulus K [Pa], >= 0");
  ac->add_option("--mu", o.mu, "shear modulus mu [Pa], > 0");
  ac->add_option("--v-p", o.vp, "P-wave speed v_p [m/s], > 0");
  ac->add_option("--v-s", o.vs, "S-wave speed v_s [m/s], > 0");
  ac->callback([opts] { run_acoustics(*opts); });
}

}  // namespace granpack::cli
