// granpack theory emt|gap|scema|single-particle|acoustics: the theories of
// the paper from plain numbers, as JSON on stdout (docs/theory.md; the
// reports: workflow/theory_job.h). Bad values exit 2, naming the
// parameter. `--in packing.h5` (emt, scema, single-particle) takes the
// material, the dimension, p, the contact density phi_nr Z_nr and the
// contacts from a packing instead.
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
#include "workflow/theory_job.h"

namespace granpack::cli {

namespace {

// The request, with the list options and the packing as they are written
// on the command line.
struct TheoryOptions {
  TheoryRequest request;
  std::string fit, contacts = "6:1";
  std::string in;  // packing.h5: overrides the material, p, phi, Z and the contacts
};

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

// Prints the report of `theory` for the options as parsed.
void run(nlohmann::json (*theory)(const TheoryRequest&), const TheoryOptions& o, bool reads_packing) {
  TheoryRequest r = o.request;
  if (!o.fit.empty()) r.fit = parse_pairs("--fit", o.fit);
  r.contacts = parse_pairs("--contacts-per-grain", o.contacts);
  if (reads_packing && !o.in.empty()) {
    r.packing = theory_inputs_of_file(o.in);
    r.source = o.in;
  }
  std::puts(theory(r).dump(2).c_str());
}

void add_material(CLI::App* c, TheoryRequest& o) {
  c->add_option("--mu-g", o.mu_g, "grain shear modulus mu_g [Pa], > 0")->capture_default_str();
  c->add_option("--nu-g", o.nu_g, "grain Poisson ratio nu_g, in (-1, 0.5)")->capture_default_str();
  c->add_option("--rho-g", o.rho_g, "grain density rho_g [kg/m^3], > 0")->capture_default_str();
}

void add_state(CLI::App* c, TheoryRequest& o) {
  c->add_option("--p", o.p, "confining pressure p [Pa] (2D: [Pa m]), > 0 (default 1e5 Pa; 2D 20 Pa m)");
  c->add_option("--phi", o.phi,
                "volume (2D: area) fraction phi of the load-bearing grains, in (0, 1) (default 0.64; 2D 0.84)");
  c->add_option("--alpha", o.alpha, "tangential stiffness scale alpha (k_t -> alpha k_t), >= 0")->capture_default_str();
}

void add_dimension(CLI::App* c, TheoryRequest& o) {
  c->add_option("--dim", o.dim, "dimension, 3 or 2 (spheres with centres in a plane); default 3, or the packing's");
  c->add_option("--radius", o.radius, "grain radius R [m], > 0 (2D; with --in: sqrt(<R^2>) of the non-rattlers)")
      ->capture_default_str();
}

}  // namespace

void add_theory_command(CLI::App& app) {
  auto opts = std::make_shared<TheoryOptions>();
  TheoryRequest& o = opts->request;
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
  emt->add_option("--in", opts->in, "packing.h5: take the material, dimension, p, phi and Z of the non-rattlers from it");
  emt->callback([opts] { run(emt_report, *opts, true); });

  auto* gap = cmd->add_subcommand("gap", "gap-distribution EMT, Eqs. (35), (36), (37); --fit fits a_1 to K(p)");
  add_state(gap, o);
  add_material(gap, o);
  gap->add_option("--Zc", o.Zc, "contacts per grain at p -> 0, Z_c > 0 (default 6; 2D 4)");
  gap->add_option("--a1", o.a1, "gap density a_1 [1/m] per unit half-gap, >= 0")->capture_default_str();
  gap->add_option("--dim", o.dim, "dimension, 3 or 2 (spheres with centres in a plane); default 3");
  gap->add_option("--radius", o.radius, "grain radius R [m], > 0")->capture_default_str();
  gap->add_option("--fit", opts->fit, "measured bulk moduli 'p1:K1,p2:K2,...' [Pa:Pa] to fit a_1 to");
  gap->callback([opts] { run(gap_report, *opts, false); });

  auto* scema = cmd->add_subcommand("scema", "sc-EMA over the contacts per grain, Eqs. (39), (40), (41), (43), (44)");
  add_state(scema, o);
  add_material(scema, o);
  scema->add_option("--contacts-per-grain", opts->contacts, "distribution 'Z1:c1,Z2:c2,...' (fractions are normalised)")
      ->capture_default_str();
  add_dimension(scema, o);
  scema->add_option("--in", opts->in,
                    "packing.h5: take the material, dimension, p, phi and contacts per grain of the non-rattlers from it");
  scema->callback([opts] { run(scema_report, *opts, true); });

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
  sp->add_option("--in", opts->in, "packing.h5: run on its non-rattler grains and their contacts (dimension: the packing's)");
  sp->callback([opts] { run(single_particle_report, *opts, true); });

  auto* ac = cmd->add_subcommand("acoustics", "v_p, v_s from K, mu (Eqs. (1), (2)) or K, mu from v_p, v_s");
  ac->add_option("--phi", o.phi, "volume fraction phi of all grains (rho = phi rho_g), in (0, 1) (default 0.64)");
  ac->add_option("--rho-g", o.rho_g, "grain density rho_g [kg/m^3], > 0")->capture_default_str();
  ac->add_option("--K", o.K, "bulk modulus K [Pa], >= 0");
  ac->add_option("--mu", o.mu, "shear modulus mu [Pa], > 0");
  ac->add_option("--v-p", o.vp, "P-wave speed v_p [m/s], > 0");
  ac->add_option("--v-s", o.vs, "S-wave speed v_s [m/s], > 0");
  ac->callback([opts] { run(acoustics_report, *opts, false); });
}

}  // namespace granpack::cli
